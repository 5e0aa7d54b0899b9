# Multi-process integration tests. tests/support is the shared harness (also usable by the
# services' own multi-process tests: link dsaa_test_support).
dsaa_library(dsaa_test_support SOURCES support/src/harness.cpp support/src/netns.cpp DEPS dsaa_process dsaa_runtime yaml-cpp Threads::Threads)
target_include_directories(dsaa_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support/include)
target_compile_definitions(dsaa_test_support PUBLIC
  DSAA_DEPLOY_DIR="${DSAA_DEPLOY_DIR}" DSAA_BIN_DIR="${CMAKE_BINARY_DIR}/bin")

file(GLOB _test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _test_dirs)
foreach(_d ${_test_dirs})
  get_filename_component(_n ${_d} NAME)
  if(NOT _n STREQUAL "support" AND EXISTS ${_d}/CMakeLists.txt)
    add_subdirectory(${_n})
  endif()
endforeach()
