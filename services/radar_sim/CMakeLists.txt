add_executable(radar_sim main.cpp)
target_link_libraries(radar_sim PRIVATE dsaa_runtime dsaa_truth_convert dsaa_radar dsaa_sim)
