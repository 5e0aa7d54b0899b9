dsaa_library(dsaa_autopilot SOURCES src/ownship_autopilot.cpp DEPS dsaa_core dsaa_config)
dsaa_test(test_autopilot_ownship SOURCES test/test_ownship_autopilot.cpp DEPS dsaa_autopilot)
