# camera service: one binary, one config per camera (deploy/config/camera_<id>.yaml).
# dsaa_camera_settings (no DDS) is also used by the scene projector to read the same configs.
dsaa_library(dsaa_camera_settings SOURCES src/camera_settings.cpp DEPS dsaa_gige dsaa_vision dsaa_config)

add_executable(camera src/main.cpp)
target_link_libraries(camera PRIVATE dsaa_runtime dsaa_camera_settings)

dsaa_test(test_camera_settings SOURCES test/test_camera_settings.cpp DEPS dsaa_camera_settings)
