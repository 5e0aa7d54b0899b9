# Helpers shared by every CMakeLists.txt in the tree.

# Development aid for a tree being edited by several people at once: with
# -DDSAA_TOLERATE_MISSING=ON a library/test/benchmark whose sources are not written yet is
# skipped with a warning instead of failing the whole configuration. OFF (the default, and in
# CI) a missing source is an error.
option(DSAA_TOLERATE_MISSING "Skip targets whose sources do not exist yet" OFF)
function(_dsaa_sources_exist out)
  set(${out} TRUE PARENT_SCOPE)
  if(NOT DSAA_TOLERATE_MISSING)
    return()
  endif()
  foreach(_s ${ARGN})
    if(NOT IS_ABSOLUTE ${_s})
      set(_s ${CMAKE_CURRENT_SOURCE_DIR}/${_s})
    endif()
    if(NOT EXISTS ${_s})
      message(WARNING "skipping a target: ${_s} does not exist yet")
      set(${out} FALSE PARENT_SCOPE)
      return()
    endif()
  endforeach()
endfunction()

# dsaa_library(NAME SOURCES ... DEPS ...) — a static library in common/ or services/runtime.
function(dsaa_library name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  _dsaa_sources_exist(_ok ${A_SOURCES})
  if(NOT _ok)
    return()
  endif()
  add_library(${name} STATIC ${A_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC ${A_DEPS})
endfunction()

# dsaa_test(NAME SOURCES ... DEPS ... [LABELS ...] [TIMEOUT s] [OWN_MAIN]) — a GoogleTest program run by ctest.
function(dsaa_test name)
  if(NOT DSAA_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(A "OWN_MAIN" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  _dsaa_sources_exist(_ok ${A_SOURCES})
  if(NOT _ok)
    return()
  endif()
  add_executable(${name} ${A_SOURCES})
  if(A_OWN_MAIN)
    target_link_libraries(${name} PRIVATE ${A_DEPS} GTest::gtest Threads::Threads)
  else()
    target_link_libraries(${name} PRIVATE ${A_DEPS} GTest::gtest GTest::gtest_main Threads::Threads)
  endif()
  target_compile_definitions(${name} PRIVATE
    DSAA_SHARED_DATA="${DSAA_SHARED_DATA}"
    DSAA_DEPLOY_DIR="${DSAA_DEPLOY_DIR}"
    DSAA_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    DSAA_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 120)
  endif()
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${A_TIMEOUT} LABELS "${A_LABELS}")
endfunction()

# dsaa_benchmark(NAME SOURCES ... DEPS ...) — a Google Benchmark program (never a ctest test).
function(dsaa_benchmark name)
  if(NOT DSAA_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  _dsaa_sources_exist(_ok ${A_SOURCES})
  if(NOT _ok)
    return()
  endif()
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_DEPS} benchmark::benchmark Threads::Threads)
  target_compile_definitions(${name} PRIVATE DSAA_SHARED_DATA="${DSAA_SHARED_DATA}" DSAA_DEPLOY_DIR="${DSAA_DEPLOY_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endfunction()
