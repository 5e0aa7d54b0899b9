add_executable(dsaa-launch launcher/main.cpp launcher/topology.cpp launcher/monitor.cpp)
target_include_directories(dsaa-launch PRIVATE launcher)
target_link_libraries(dsaa-launch PRIVATE dsaa_runtime dsaa_process dsaa_config dsaa_can_socket)
target_compile_definitions(dsaa-launch PRIVATE DSAA_BIN_DIR="${CMAKE_BINARY_DIR}/bin")

dsaa_test(test_launcher_topology SOURCES launcher/topology.cpp launcher/test_topology.cpp DEPS dsaa_config)
target_include_directories(test_launcher_topology PRIVATE launcher)
dsaa_test(test_launcher_restart SOURCES launcher/test_restart.cpp DEPS dsaa_process TIMEOUT 120 LABELS multiprocess)
