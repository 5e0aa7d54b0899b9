add_executable(fusion main.cpp)
target_link_libraries(fusion PRIVATE dsaa_runtime dsaa_sensor_convert dsaa_tracking)

# Multi-process: needs the scenario, navigation, radar_sim, radar and fusion binaries built.
dsaa_test(test_integration_fusion_chain SOURCES test/test_fusion_chain.cpp
  DEPS dsaa_test_support dsaa_runtime dsaa_core TIMEOUT 240 LABELS integration)
