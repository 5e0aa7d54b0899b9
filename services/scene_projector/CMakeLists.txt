# scene_projector: renders each camera's view from truth and serves it as a GigE Vision device.
# Needs the renderer (common/render); without it only the camera service is built.
if(TARGET dsaa_render)
  dsaa_library(dsaa_scene_projection SOURCES src/projection.cpp src/frame_handover.cpp
               DEPS dsaa_render dsaa_msgs dsaa_truth_convert)
  target_include_directories(dsaa_scene_projection PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  add_executable(scene_projector src/main.cpp)
  target_link_libraries(scene_projector PRIVATE dsaa_scene_projection dsaa_runtime dsaa_gige
                        dsaa_camera_settings)
endif()
if(TARGET dsaa_scene_projection)
  dsaa_test(test_render_pacer SOURCES test/test_render_pacer.cpp DEPS dsaa_scene_projection)
  dsaa_test(test_frame_handover SOURCES test/test_frame_handover.cpp DEPS dsaa_scene_projection)
endif()
