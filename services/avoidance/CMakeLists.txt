add_executable(avoidance main.cpp)
target_link_libraries(avoidance PRIVATE dsaa_runtime dsaa_avoid)
