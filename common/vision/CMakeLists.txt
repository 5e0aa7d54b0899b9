dsaa_library(dsaa_vision
  SOURCES src/camera_model.cpp
  DEPS dsaa_core dsaa_config opencv_core opencv_imgproc)

dsaa_test(test_vision_camera_model SOURCES test/test_camera_model.cpp DEPS dsaa_vision)
