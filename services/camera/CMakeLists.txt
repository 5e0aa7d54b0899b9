# camera service: one binary, one config per camera (deploy/config/camera_<id>.yaml).
# dsaa_camera_settings (no DDS) is also used by the scene projector to read the same configs.
dsaa_library(dsaa_camera_settings SOURCES src/camera_settings.cpp DEPS dsaa_gige dsaa_vision dsaa_config)

add_executable(camera src/main.cpp)
target_link_libraries(camera PRIVATE dsaa_runtime dsaa_camera_settings)

dsaa_test(test_camera_settings SOURCES test/test_camera_settings.cpp DEPS dsaa_camera_settings)

# Multi-process pipeline test: needs the projector (and so the renderer).
if(TARGET dsaa_render AND TARGET dsaa_runtime)
  dsaa_test(test_camera_pipeline SOURCES test/test_camera_pipeline.cpp
            DEPS dsaa_scene_projection dsaa_camera_settings dsaa_runtime dsaa_test_support TIMEOUT 240)
  if(TARGET test_camera_pipeline)
    add_dependencies(test_camera_pipeline camera scene_projector)
    set_tests_properties(test_camera_pipeline PROPERTIES RESOURCE_LOCK gige_loopback)
  endif()
endif()

if(TARGET dsaa_runtime)
  dsaa_benchmark(bench_camera_pipeline SOURCES bench/bench_camera_pipeline.cpp DEPS dsaa_runtime dsaa_gige)
  if(TARGET bench_camera_pipeline)
    target_compile_definitions(bench_camera_pipeline PRIVATE DSAA_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                               DSAA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    add_dependencies(bench_camera_pipeline camera)
  endif()
endif()
