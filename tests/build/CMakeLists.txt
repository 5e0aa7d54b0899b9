# The build itself: a second `cmake --build` with nothing changed does nothing (no step runs at
# every build: DDS secrets and the fuzz targets are rebuilt only when their inputs change).
# A dry run (make -n): the check never builds while other tests run.
add_test(NAME test_noop_build COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_noop_build.sh ${CMAKE_BINARY_DIR})
set_tests_properties(test_noop_build PROPERTIES TIMEOUT 300 LABELS build)
