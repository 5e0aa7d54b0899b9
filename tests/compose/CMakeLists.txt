# The compose simulation in podman containers (issue 19; docs/deployment.md, "Containers"):
# scripts/compose.sh test builds the image from build/bin (cached), runs the quasi-frontal
# encounter with one container per box on an internal bridge network and checks the report as
# the main job does. Skipped (exit 77) only where podman cannot run containers.
if(NOT DSAA_BUILD_TESTS)
  return()
endif()
add_test(NAME test_compose_encounter COMMAND ${CMAKE_SOURCE_DIR}/scripts/compose.sh test)
set_tests_properties(test_compose_encounter PROPERTIES
  ENVIRONMENT "DSAA_BUILD_DIR=${CMAKE_BINARY_DIR};DSAA_COMPOSE_OUT=${CMAKE_BINARY_DIR}/compose_test;DSAA_COMPOSE_PROJECT=dsaa_ctest"
  TIMEOUT 900 SKIP_RETURN_CODE 77 LABELS "integration;container"
  # the whole system on 2 cores, as test_integration_full_system
  RUN_SERIAL TRUE)
