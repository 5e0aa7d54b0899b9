add_executable(fusion main.cpp)
target_link_libraries(fusion PRIVATE dsaa_runtime dsaa_tracking)
