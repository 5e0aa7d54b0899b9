# The CAN stack on a real Linux kernel: run_vm.sh boots qemu-system-x86_64 (software
# emulation, no KVM) with Debian's linux-image-amd64 kernel and a busybox initramfs holding
# the CAN modules, can-utils and the test binaries, creates vcan0 and runs test_can_socket and
# test_can_vm_peer there (docs/can.md, "Tests"). Skipped (exit 77) only when qemu cannot run.
dsaa_test(test_can_vm_peer SOURCES test_can_vm_peer.cpp
  DEPS dsaa_can_socket dsaa_test_support dsaa_runtime TIMEOUT 240 LABELS integration OWN_MAIN)
if(TARGET test_can_vm_peer)
  target_include_directories(test_can_vm_peer PRIVATE ${CMAKE_SOURCE_DIR}/common/can/test)
  target_link_libraries(test_can_vm_peer PRIVATE GTest::gtest_main)
  # On a host without AF_CAN it skips (ctest says so); inside the VM it runs.
  set_tests_properties(test_can_vm_peer PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  add_test(NAME test_can_vm
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_vm.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  set_tests_properties(test_can_vm PROPERTIES TIMEOUT 360 SKIP_RETURN_CODE 77 LABELS "integration;vm")
endif()

# The bridge's CAN in -> DDS out latency, inside the VM: run_vm.sh BUILD SRC --bench.
dsaa_benchmark(bench_can_bridge SOURCES bench_can_bridge.cpp DEPS dsaa_can_socket dsaa_test_support dsaa_runtime)
