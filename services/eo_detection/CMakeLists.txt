add_executable(eo_detection main.cpp)
target_link_libraries(eo_detection PRIVATE dsaa_runtime dsaa_eo dsaa_vision opencv_imgproc)

dsaa_test(test_eo_detection_service SOURCES test/test_eo_detection_service.cpp
  DEPS dsaa_runtime dsaa_vision opencv_imgproc TIMEOUT 90 LABELS multiprocess)
