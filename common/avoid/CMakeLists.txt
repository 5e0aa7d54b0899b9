dsaa_library(dsaa_avoid
  SOURCES src/cpa.cpp src/detector.cpp src/alerting.cpp src/threat.cpp src/daa_alerting.cpp
          src/maneuver.cpp src/avoidance.cpp src/avoidance_inputs.cpp src/closed_loop.cpp
  DEPS dsaa_core dsaa_config dsaa_daa dsaa_autopilot dsaa_tracking)
dsaa_test(test_avoid_cpa SOURCES test/test_cpa.cpp DEPS dsaa_avoid)
dsaa_test(test_avoid_detector SOURCES test/test_detector.cpp DEPS dsaa_avoid)
dsaa_test(test_avoid_alerting SOURCES test/test_alerting.cpp DEPS dsaa_avoid)
dsaa_test(test_avoid_daa_alerting SOURCES test/test_daa_alerting.cpp DEPS dsaa_avoid)
dsaa_test(test_avoid_closed_loop SOURCES test/test_closed_loop.cpp DEPS dsaa_avoid TIMEOUT 600)
dsaa_test(test_avoid_maneuver SOURCES test/test_maneuver.cpp DEPS dsaa_avoid)
dsaa_benchmark(bench_avoid SOURCES bench/bench_avoid.cpp DEPS dsaa_avoid)
dsaa_test(test_avoid_threat SOURCES test/test_threat.cpp DEPS dsaa_avoid)
dsaa_test(test_avoid_inputs SOURCES test/test_avoidance_inputs.cpp DEPS dsaa_avoid)
