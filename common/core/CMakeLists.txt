dsaa_library(dsaa_core
  SOURCES src/frames.cpp src/clock.cpp src/stats.cpp src/log_limiter.cpp src/request_watch.cpp src/token_bucket.cpp
  DEPS Eigen3::Eigen Threads::Threads)

dsaa_test(test_core_frames SOURCES test/test_frames.cpp DEPS dsaa_core)
dsaa_test(test_core_units SOURCES test/test_units.cpp DEPS dsaa_core)
dsaa_test(test_core_clock SOURCES test/test_clock.cpp DEPS dsaa_core)
dsaa_test(test_core_stats SOURCES test/test_stats.cpp DEPS dsaa_core)
dsaa_test(test_core_log_limiter SOURCES test/test_log_limiter.cpp DEPS dsaa_core)
dsaa_test(test_core_request_watch SOURCES test/test_request_watch.cpp DEPS dsaa_core)
