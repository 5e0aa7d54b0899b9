# Evaluation: metrics of a run against truth (thesis tables 5.2, 6.1, 6.2), DDS-free.
dsaa_library(dsaa_evaluation SOURCES src/metrics.cpp DEPS dsaa_core Eigen3::Eigen)

dsaa_test(test_evaluation_metrics SOURCES test/test_metrics.cpp DEPS dsaa_evaluation)

# The dsaa-report tool lives in services/tools/report (no services/tools/CMakeLists.txt yet).
if(NOT EXISTS ${CMAKE_SOURCE_DIR}/services/tools/CMakeLists.txt AND EXISTS ${CMAKE_SOURCE_DIR}/services/tools/report/CMakeLists.txt)
  add_subdirectory(${CMAKE_SOURCE_DIR}/services/tools/report ${CMAKE_BINARY_DIR}/services/tools/report)
endif()
