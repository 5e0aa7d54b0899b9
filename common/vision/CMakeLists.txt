dsaa_library(dsaa_vision
  SOURCES src/camera_model.cpp src/search_window.cpp src/thresholds.cpp src/segmentation.cpp
          src/labeling.cpp src/false_alarm.cpp src/detector.cpp src/evaluation.cpp src/frame_store.cpp
          src/horizon.cpp src/small_target.cpp src/candidates.cpp
  DEPS dsaa_core dsaa_config opencv_core opencv_imgproc)

dsaa_test(test_vision_camera_model SOURCES test/test_camera_model.cpp DEPS dsaa_vision)
dsaa_test(test_vision_search_window SOURCES test/test_search_window.cpp DEPS dsaa_vision)
dsaa_test(test_vision_thresholds SOURCES test/test_thresholds.cpp DEPS dsaa_vision)
dsaa_test(test_vision_segmentation SOURCES test/test_segmentation.cpp DEPS dsaa_vision)
dsaa_test(test_vision_labeling SOURCES test/test_labeling.cpp DEPS dsaa_vision)
dsaa_test(test_vision_false_alarm SOURCES test/test_false_alarm.cpp DEPS dsaa_vision)
dsaa_test(test_vision_detector SOURCES test/test_detector.cpp DEPS dsaa_vision)
dsaa_test(test_vision_evaluation SOURCES test/test_evaluation.cpp DEPS dsaa_vision)
dsaa_benchmark(bench_vision_detector SOURCES bench/bench_detector.cpp DEPS dsaa_vision)
# The per-pixel loops are written to vectorize; -O3 lets GCC do it in RelWithDebInfo too.
set_source_files_properties(src/segmentation.cpp src/labeling.cpp src/false_alarm.cpp PROPERTIES COMPILE_OPTIONS "-O3")
# small_target.cpp also without errno for sqrt (nothing reads errno): its noise loops' square roots
# vectorize (the scalar sqrt with its errno branch was a quarter of an acquisition answer).
set_source_files_properties(src/small_target.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno")
dsaa_test(test_vision_frame_store SOURCES test/test_frame_store.cpp DEPS dsaa_vision)

dsaa_test(test_vision_horizon SOURCES test/test_horizon.cpp DEPS dsaa_vision)
dsaa_test(test_vision_small_target SOURCES test/test_small_target.cpp DEPS dsaa_vision)
dsaa_test(test_vision_candidates SOURCES test/test_candidates.cpp DEPS dsaa_vision)
dsaa_test(test_vision_screening SOURCES test/test_screening.cpp DEPS dsaa_vision)
