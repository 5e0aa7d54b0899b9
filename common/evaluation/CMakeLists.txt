# Evaluation: metrics of a run against truth (thesis tables 5.2, 6.1, 6.2), DDS-free.
dsaa_library(dsaa_evaluation SOURCES src/metrics.cpp src/definition.cpp src/run_score.cpp DEPS dsaa_core dsaa_config Eigen3::Eigen)

dsaa_test(test_evaluation_metrics SOURCES test/test_metrics.cpp DEPS dsaa_evaluation)

dsaa_test(test_evaluation_definition SOURCES test/test_definition.cpp DEPS dsaa_evaluation)
