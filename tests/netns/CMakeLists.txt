dsaa_test(test_netns_split SOURCES test_netns_split.cpp
  DEPS dsaa_test_support dsaa_runtime TIMEOUT 180 LABELS integration OWN_MAIN)

# The main job's encounter over two namespaces joined by a bad Ethernet link (2 ms, 1 % each
# way), against a clean one (docs/deployment.md, "Two boxes under a bad network"): the link is a
# qemu VM (TCG, Debian's kernel) bridging the namespaces with the kernel's netem qdisc on each
# egress, as this host's kernel has none (tests/netns/netem_vm.sh). Skipped (exit 77, the
# reason printed) when not root or when qemu or that kernel cannot run here; by hand,
# `bad_link_encounter.sh --link emulator` uses the user-space link_emulator.py instead. The
# whole system twice (~4 min), RUN_SERIAL.
if(DSAA_BUILD_TESTS)
  add_test(NAME test_netns_bad_link COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_link_encounter.sh --link vm-netem ${CMAKE_BINARY_DIR}/bad_link_test)
  set_tests_properties(test_netns_bad_link PROPERTIES ENVIRONMENT "DSAA_BUILD_DIR=${CMAKE_BINARY_DIR}"
    TIMEOUT 480 SKIP_RETURN_CODE 77 LABELS "integration;netem;vm" RUN_SERIAL TRUE)
endif()
