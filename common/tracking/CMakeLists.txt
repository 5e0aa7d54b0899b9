dsaa_library(dsaa_tracking
  SOURCES src/motion_model.cpp src/nav_history.cpp src/measurement_model.cpp src/ekf.cpp src/imm.cpp
          src/assignment.cpp src/track_filter.cpp src/validation.cpp src/tracker_config.cpp
          src/tracker.cpp src/reference_tracker.cpp src/metrics.cpp
  DEPS dsaa_core dsaa_config Eigen3::Eigen)

foreach(_t motion_model measurement_model nav_history assignment metrics track_filter tracker tracker_config
    eo_acquisition imm reference_tracker)
  dsaa_test(test_tracking_${_t} SOURCES test/test_${_t}.cpp DEPS dsaa_tracking)
endforeach()
dsaa_test(test_tracking_consistency SOURCES test/test_consistency.cpp DEPS dsaa_tracking TIMEOUT 300)
dsaa_test(test_tracking_fusion SOURCES test/test_fusion.cpp DEPS dsaa_tracking TIMEOUT 300)

dsaa_benchmark(bench_tracking SOURCES bench/bench_tracker.cpp DEPS dsaa_tracking)
