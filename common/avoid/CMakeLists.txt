dsaa_library(dsaa_avoid
  SOURCES src/cpa.cpp src/detector.cpp src/alerting.cpp src/threat.cpp
  DEPS dsaa_core dsaa_config dsaa_daa dsaa_autopilot)
dsaa_test(test_avoid_cpa SOURCES test/test_cpa.cpp DEPS dsaa_avoid)
dsaa_test(test_avoid_detector SOURCES test/test_detector.cpp DEPS dsaa_avoid)
dsaa_test(test_avoid_alerting SOURCES test/test_alerting.cpp DEPS dsaa_avoid)
