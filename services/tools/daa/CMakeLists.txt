add_executable(dsaa-daa main.cpp)
target_link_libraries(dsaa-daa PRIVATE dsaa_avoid dsaa_daa dsaa_config)
