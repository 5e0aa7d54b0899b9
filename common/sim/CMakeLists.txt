dsaa_library(dsaa_sim
  SOURCES src/trajectory.cpp src/encounter.cpp src/engine.cpp src/nav_errors.cpp src/truth.cpp src/radar_truth.cpp
  DEPS dsaa_core dsaa_config dsaa_daa dsaa_autopilot dsaa_radar)
dsaa_test(test_sim_trajectory SOURCES test/test_trajectory.cpp DEPS dsaa_sim)
dsaa_test(test_sim_encounter SOURCES test/test_encounter.cpp DEPS dsaa_sim)
dsaa_test(test_sim_nav_errors SOURCES test/test_nav_errors.cpp DEPS dsaa_sim)
