# recorder — every topic of the bus into one SQLite recording (README.md).
add_library(dsaa_bus_types INTERFACE)
target_include_directories(dsaa_bus_types INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dsaa_bus_types INTERFACE dsaa_msgs fastrtps fastcdr)

add_executable(recorder main.cpp)
target_link_libraries(recorder PRIVATE dsaa_runtime dsaa_recording dsaa_bus_types)
