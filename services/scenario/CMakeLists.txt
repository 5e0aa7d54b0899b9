add_executable(scenario main.cpp)
target_link_libraries(scenario PRIVATE dsaa_runtime dsaa_sim)
