cmake_minimum_required(VERSION 3.16)
project(dsaa VERSION 0.1.0 LANGUAGES C CXX)

# DSAA — detect, sense and avoid. One CMake project; every library in common/ is free of DDS,
# every service in services/ is a thin DDS shell over them. See docs/architecture.md.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

option(DSAA_BUILD_TESTS "Build unit and integration tests" ON)
option(DSAA_BUILD_BENCHMARKS "Build Google Benchmark programs" ON)

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET aravis-0.8)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
if(DSAA_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
endif()
if(DSAA_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Shared locations, visible to every test: the shared reference data and the deploy tree.
# -DDSAA_SHARED_DATA=... overrides it (a git worktree elsewhere than beside shared/).
if(NOT DSAA_SHARED_DATA)
  get_filename_component(DSAA_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" ABSOLUTE)
endif()
set(DSAA_DEPLOY_DIR "${CMAKE_SOURCE_DIR}/deploy")

include(cmake/dsaa.cmake)

# DDS Security material (docs/security.md): the CA, every identity's certificate and the signed
# governance and permissions, made (or kept, when current) from deploy/security/permissions.yaml
# into the git-ignored deploy/secrets/dds when the table or the script changed; scripts/setup.sh
# (which scripts/build.sh and scripts/test.sh run) runs it every time, which also renews what is
# about to expire. Services and the test suite use it.
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/dds_secrets.stamp
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/dds_secrets.py --quiet
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_BINARY_DIR}/dds_secrets.stamp
  DEPENDS ${CMAKE_SOURCE_DIR}/deploy/security/permissions.yaml ${CMAKE_SOURCE_DIR}/scripts/dds_secrets.py
  COMMENT "DDS Security material (scripts/dds_secrets.py)"
  VERBATIM)
add_custom_target(dds_secrets ALL DEPENDS ${CMAKE_BINARY_DIR}/dds_secrets.stamp)

add_subdirectory(idl)

# Libraries first (they depend only on each other), then services and tools.
file(GLOB _common_dirs LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/common/*)
list(SORT _common_dirs)
foreach(_order core config)
  if(EXISTS ${CMAKE_SOURCE_DIR}/common/${_order}/CMakeLists.txt)
    add_subdirectory(common/${_order})
  endif()
endforeach()
foreach(_d ${_common_dirs})
  get_filename_component(_n ${_d} NAME)
  if(NOT _n STREQUAL "core" AND NOT _n STREQUAL "config" AND EXISTS ${_d}/CMakeLists.txt)
    add_subdirectory(common/${_n})
  endif()
endforeach()

if(EXISTS ${CMAKE_SOURCE_DIR}/services/runtime/CMakeLists.txt)
  add_subdirectory(services/runtime)
endif()
file(GLOB _service_dirs LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/services/*)
list(SORT _service_dirs)
foreach(_d ${_service_dirs})
  get_filename_component(_n ${_d} NAME)
  if(NOT _n STREQUAL "runtime" AND EXISTS ${_d}/CMakeLists.txt)
    add_subdirectory(services/${_n})
  endif()
endforeach()

if(EXISTS ${CMAKE_SOURCE_DIR}/deploy/CMakeLists.txt)
  add_subdirectory(deploy)
endif()
if(DSAA_BUILD_TESTS AND EXISTS ${CMAKE_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
