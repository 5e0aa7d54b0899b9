# dsaa-batch — the whole chain in one process over a folder of encounters (docs/batch.md).
add_executable(dsaa-batch main.cpp)
target_link_libraries(dsaa-batch PRIVATE dsaa_pipeline dsaa_sim dsaa_core Threads::Threads)
target_compile_definitions(dsaa-batch PRIVATE DSAA_DEFAULT_BATCH_CONFIG="${CMAKE_SOURCE_DIR}/deploy/config/batch.yaml")
dsaa_test(test_batch_cli SOURCES test/test_batch_cli.cpp DEPS dsaa_core TIMEOUT 300 LABELS batch)
add_dependencies(test_batch_cli dsaa-batch)
