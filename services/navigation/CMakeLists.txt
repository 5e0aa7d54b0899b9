add_executable(navigation main.cpp)
target_link_libraries(navigation PRIVATE dsaa_runtime dsaa_sim)
