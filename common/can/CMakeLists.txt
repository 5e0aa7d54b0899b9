# dsaa_can — the CAN message catalogue to the flight control computer, its bit-exact codec
# and the DBC writer/reader (no sockets, no DDS); dsaa_can_socket — the SocketCAN transport
# (Linux raw CAN sockets). docs/can.md.
dsaa_library(dsaa_can SOURCES src/catalogue.cpp src/codec.cpp src/dbc.cpp)
dsaa_library(dsaa_can_socket SOURCES src/socket.cpp DEPS dsaa_can)

add_executable(dsaa-can-dbc tools/dsaa_can_dbc.cpp)
target_link_libraries(dsaa-can-dbc PRIVATE dsaa_can)
set_target_properties(dsaa-can-dbc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

dsaa_test(test_can_codec SOURCES test/test_codec.cpp DEPS dsaa_can)
dsaa_test(test_can_dbc SOURCES test/test_dbc.cpp DEPS dsaa_can)
# The socket round trips need a kernel with AF_CAN and a vcan0: run inside the VM of
# tests/can_vm (on this host it reports the missing AF_CAN and skips).
dsaa_test(test_can_socket SOURCES test/test_socket.cpp DEPS dsaa_can_socket)

dsaa_benchmark(bench_can SOURCES bench/bench_can.cpp DEPS dsaa_can)
if(TARGET test_can_socket)
  set_tests_properties(test_can_socket PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endif()
