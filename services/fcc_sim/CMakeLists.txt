add_executable(fcc_sim main.cpp)
target_link_libraries(fcc_sim PRIVATE dsaa_runtime dsaa_sim dsaa_can_socket)
