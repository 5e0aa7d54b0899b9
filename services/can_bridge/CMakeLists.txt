add_executable(can_bridge main.cpp)
target_link_libraries(can_bridge PRIVATE dsaa_runtime dsaa_can_socket)
