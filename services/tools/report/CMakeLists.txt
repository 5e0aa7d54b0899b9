# dsaa-report — the evaluation report of a recorded run (README.md).
add_executable(dsaa-report main.cpp)
target_link_libraries(dsaa-report PRIVATE dsaa_evaluation dsaa_recording dsaa_bus_types dsaa_core)
target_compile_definitions(dsaa-report PRIVATE DSAA_REPORT_PLOTS_PY="${CMAKE_CURRENT_SOURCE_DIR}/plots.py"
                           DSAA_DEFAULT_EVALUATION_CONFIG="${CMAKE_SOURCE_DIR}/deploy/config/evaluation.yaml")
