dsaa_test(test_integration_radar_chain SOURCES test_radar_chain.cpp
  DEPS dsaa_test_support dsaa_runtime dsaa_core TIMEOUT 240 LABELS integration)
