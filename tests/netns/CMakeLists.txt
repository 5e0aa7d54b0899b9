dsaa_test(test_netns_split SOURCES test_netns_split.cpp
  DEPS dsaa_test_support dsaa_runtime TIMEOUT 180 LABELS integration OWN_MAIN)

# The main job's encounter over two namespaces joined by a user-space bad link (2 ms, 1 %:
# this kernel has no netem), against a clean one (docs/deployment.md, "Two boxes under a bad
# network"). Root only (exit 77 otherwise); the whole system twice, RUN_SERIAL.
if(DSAA_BUILD_TESTS)
  add_test(NAME test_netns_bad_link COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_link_encounter.sh ${CMAKE_BINARY_DIR}/bad_link_test)
  set_tests_properties(test_netns_bad_link PROPERTIES ENVIRONMENT "DSAA_BUILD_DIR=${CMAKE_BINARY_DIR}"
    TIMEOUT 900 SKIP_RETURN_CODE 77 LABELS "integration;netem" RUN_SERIAL TRUE)
endif()
