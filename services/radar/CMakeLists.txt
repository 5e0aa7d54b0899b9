add_executable(radar main.cpp)
target_link_libraries(radar PRIVATE dsaa_runtime dsaa_sensor_convert dsaa_radar)
