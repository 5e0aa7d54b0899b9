# libFuzzer targets (docs/fuzzing.md). tests/fuzz/src is a CMake project of its own, built with
# clang-14, ASan and UBSan into build/fuzz as an external project of this build (a
# `cmake --build build` rebuilds it when a source it compiles changed); each target then runs DSAA_FUZZ_SECONDS in ctest
# from its seed corpus tests/fuzz/<target>/. No clang-14 or no libFuzzer runtime: the test
# test_fuzz_toolchain fails and says what to install (scripts/setup.sh installs both).
option(DSAA_FUZZ "Build the libFuzzer targets with clang-14 and run each briefly in ctest" ON)
set(DSAA_FUZZ_SECONDS 12 CACHE STRING "Seconds each fuzz target runs in ctest")
if(NOT DSAA_FUZZ)
  return()
endif()
set(DSAA_FUZZ_TARGETS radar mavlink daa daidalus_conf config gcs_http)

find_program(DSAA_FUZZ_CXX clang++-14)
find_program(DSAA_FUZZ_CC clang-14)
set(_why "")
if(NOT DSAA_FUZZ_CXX OR NOT DSAA_FUZZ_CC)
  set(_why "clang-14 / clang++-14 not found")
else()
  # Can it link a sanitized libFuzzer program? (Debian libclang-rt-14-dev, libfuzzer-14-dev)
  set(_probe ${CMAKE_CURRENT_BINARY_DIR}/toolchain_probe)
  file(WRITE ${_probe}.cpp "#include <cstddef>\n#include <cstdint>\nextern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n")
  execute_process(COMMAND ${DSAA_FUZZ_CXX} -fsanitize=fuzzer,address,undefined ${_probe}.cpp -o ${_probe}
                  RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _out)
  if(NOT _rc EQUAL 0)
    string(REPLACE "\n" " " _out "${_out}")
    set(_why "${DSAA_FUZZ_CXX} cannot link a libFuzzer program with ASan/UBSan (${_rc}): ${_out}")
  endif()
endif()
if(_why)
  message(WARNING "fuzz targets not built: ${_why}. Run scripts/setup.sh (or configure with -DDSAA_FUZZ=OFF).")
  set(_msg ${CMAKE_CURRENT_BINARY_DIR}/toolchain_missing.txt)
  file(WRITE ${_msg} "fuzz targets not built: ${_why}\nInstall clang-14, libfuzzer-14-dev and libclang-rt-14-dev: scripts/setup.sh.\n")
  add_test(NAME test_fuzz_toolchain COMMAND sh -c "cat '${_msg}' >&2; exit 1")
  set_tests_properties(test_fuzz_toolchain PROPERTIES LABELS fuzz)
  return()
endif()

include(ExternalProject)
set(DSAA_FUZZ_BUILD ${CMAKE_BINARY_DIR}/fuzz)
ExternalProject_Add(fuzz_targets
  SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/src
  BINARY_DIR ${DSAA_FUZZ_BUILD}
  CMAKE_ARGS -DCMAKE_CXX_COMPILER=${DSAA_FUZZ_CXX} -DCMAKE_C_COMPILER=${DSAA_FUZZ_CC} -DCMAKE_BUILD_TYPE=RelWithDebInfo
             -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER} -DCMAKE_C_COMPILER_LAUNCHER=${CMAKE_C_COMPILER_LAUNCHER}
  INSTALL_COMMAND "")
# Rebuilt when a source it compiles changed, not at every build: the fuzz project's own sources,
# the common libraries and the GCS web policy.
file(GLOB_RECURSE _fuzz_inputs CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*
  ${CMAKE_SOURCE_DIR}/common/*.cpp ${CMAKE_SOURCE_DIR}/common/*.hpp ${CMAKE_SOURCE_DIR}/common/*.h
  ${CMAKE_SOURCE_DIR}/common/*CMakeLists.txt
  ${CMAKE_SOURCE_DIR}/services/gcs_gateway/web_policy.*)
ExternalProject_Add_Step(fuzz_targets sources
  COMMENT "fuzz targets: sources changed"
  DEPENDEES configure DEPENDERS build
  DEPENDS ${_fuzz_inputs})

foreach(_t ${DSAA_FUZZ_TARGETS})
  # The seeds: tests/fuzz/<target>/, except `daa`, whose seeds are the real NRC encounters, read in
  # place (never copied into the repository), their first 8 KB each.
  set(_seeds ${CMAKE_CURRENT_SOURCE_DIR}/${_t})
  set(_flags "")
  if(_t STREQUAL "daa")
    set(_seeds ${DSAA_SHARED_DATA}/encounters/nrc)
    set(_flags "-max_len=8192")
  endif()
  add_test(NAME test_fuzz_${_t}
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_short.sh ${DSAA_FUZZ_BUILD}/bin/fuzz_${_t}
                   ${_seeds} ${DSAA_FUZZ_BUILD}/run/${_t} ${DSAA_FUZZ_SECONDS} ${_flags})
  set_tests_properties(test_fuzz_${_t} PROPERTIES TIMEOUT 120 LABELS fuzz)
endforeach()
