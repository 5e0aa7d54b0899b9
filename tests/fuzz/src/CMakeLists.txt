# The libFuzzer targets (docs/fuzzing.md): a CMake project of its own, built with clang-14 and
# AddressSanitizer + UndefinedBehaviorSanitizer. It builds only the libraries under test, from
# the same sources as the main build, every one instrumented. The main build drives it as an
# external project (tests/fuzz/CMakeLists.txt, build/fuzz); by hand:
#   cmake -S tests/fuzz/src -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14
#   cmake --build build-fuzz -j2 && build-fuzz/bin/fuzz_radar -runs=1000000 tests/fuzz/radar
cmake_minimum_required(VERSION 3.16)
project(dsaa_fuzz LANGUAGES C CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang (-DCMAKE_CXX_COMPILER=clang++-14), not ${CMAKE_CXX_COMPILER_ID}")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Every object instrumented for coverage (the fuzzer's guide) and checked by ASan and UBSan; an
# UBSan report aborts, so libFuzzer records it as a crash. DSAA_FUZZ_COVERAGE=ON instead builds
# for source coverage (llvm-cov, tests/fuzz/coverage.sh), without sanitizers.
option(DSAA_FUZZ_COVERAGE "Build for llvm-cov source coverage instead of with sanitizers" OFF)
if(DSAA_FUZZ_COVERAGE)
  set(DSAA_SANITIZE -fprofile-instr-generate -fcoverage-mapping)
else()
  set(DSAA_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter -fsanitize=fuzzer-no-link ${DSAA_SANITIZE})
add_link_options(${DSAA_SANITIZE})

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_path(WEBSOCKETPP_INCLUDE websocketpp/http/request.hpp REQUIRED)

get_filename_component(DSAA_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../../.. ABSOLUTE)
set(DSAA_BUILD_TESTS OFF)
set(DSAA_BUILD_BENCHMARKS OFF)
include(${DSAA_ROOT}/cmake/dsaa.cmake)
foreach(_lib core config radar mavlink daa autopilot tracking avoid)
  add_subdirectory(${DSAA_ROOT}/common/${_lib} ${CMAKE_BINARY_DIR}/common/${_lib})
endforeach()

# dsaa_fuzz_target(NAME SOURCES ... DEPS ...) — one libFuzzer program, bin/fuzz_<name>; its seed
# corpus is tests/fuzz/<name>/.
function(dsaa_fuzz_target name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(fuzz_${name} ${A_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE ${A_DEPS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

dsaa_fuzz_target(radar SOURCES fuzz_radar.cpp DEPS dsaa_radar)
dsaa_fuzz_target(mavlink SOURCES fuzz_mavlink.cpp DEPS dsaa_mavlink)
dsaa_fuzz_target(daa SOURCES fuzz_daa.cpp DEPS dsaa_daa)
dsaa_fuzz_target(daidalus_conf SOURCES fuzz_daidalus_conf.cpp DEPS dsaa_avoid)
dsaa_fuzz_target(config SOURCES fuzz_config.cpp DEPS dsaa_config dsaa_radar)
set(_gcs ${DSAA_ROOT}/services/gcs_gateway)
dsaa_fuzz_target(gcs_http SOURCES fuzz_gcs_http.cpp ${_gcs}/web_policy.cpp)
target_include_directories(fuzz_gcs_http PRIVATE ${_gcs} ${WEBSOCKETPP_INCLUDE})

# The seed maker: valid frames from the real encoders (`bin/make_seeds tests/fuzz`). Its
# coverage hooks come with the sanitizer runtime, so not in the coverage build.
if(NOT DSAA_FUZZ_COVERAGE)
  add_executable(make_seeds make_seeds.cpp)
  target_link_libraries(make_seeds PRIVATE dsaa_radar dsaa_mavlink)
endif()
