add_executable(dsaa-launch launcher/main.cpp launcher/topology.cpp launcher/systemd_units.cpp launcher/monitor.cpp)
target_include_directories(dsaa-launch PRIVATE launcher)
target_link_libraries(dsaa-launch PRIVATE dsaa_runtime dsaa_process dsaa_config dsaa_can_socket)
target_compile_definitions(dsaa-launch PRIVATE DSAA_BIN_DIR="${CMAKE_BINARY_DIR}/bin")

dsaa_test(test_launcher_topology SOURCES launcher/topology.cpp launcher/test_topology.cpp DEPS dsaa_config)
target_include_directories(test_launcher_topology PRIVATE launcher)
dsaa_test(test_launcher_restart SOURCES launcher/test_restart.cpp DEPS dsaa_process TIMEOUT 120 LABELS multiprocess)
dsaa_test(test_launcher_units SOURCES launcher/topology.cpp launcher/systemd_units.cpp launcher/test_systemd_units.cpp DEPS dsaa_config)
target_include_directories(test_launcher_units PRIVATE launcher)

# The aircraft's systemd units (deploy/systemd, generated from the aircraft topologies): current
# with their topologies, and accepted by systemd-analyze verify against a staged install.
add_test(NAME test_systemd_units COMMAND ${CMAKE_SOURCE_DIR}/scripts/install_aircraft.sh --check ${CMAKE_BINARY_DIR}/systemd_check)
set_tests_properties(test_systemd_units PROPERTIES ENVIRONMENT "DSAA_BUILD_DIR=${CMAKE_BINARY_DIR}"
  TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS "deploy")
