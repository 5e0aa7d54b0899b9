add_executable(dsaa-eo-eval main.cpp)
target_link_libraries(dsaa-eo-eval PRIVATE dsaa_vision dsaa_config opencv_videoio opencv_imgproc)
set_target_properties(dsaa-eo-eval PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_compile_definitions(dsaa-eo-eval PRIVATE DSAA_DEPLOY_DIR="${DSAA_DEPLOY_DIR}"
                                                 DSAA_EO_EVAL_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

dsaa_test(test_eo_eval SOURCES test/test_eo_eval.cpp TIMEOUT 300 LABELS data)
if(TARGET test_eo_eval)
  add_dependencies(test_eo_eval dsaa-eo-eval)
endif()
