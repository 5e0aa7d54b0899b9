add_executable(scenario main.cpp)
target_link_libraries(scenario PRIVATE dsaa_runtime dsaa_truth_convert dsaa_sim)

# Multi-process: the scenario binary flying a recorded .daa file from ../shared/data.
dsaa_test(test_scenario_recorded SOURCES test/test_scenario_recorded.cpp
  DEPS dsaa_test_support dsaa_runtime dsaa_core dsaa_sim TIMEOUT 120 LABELS integration data)
