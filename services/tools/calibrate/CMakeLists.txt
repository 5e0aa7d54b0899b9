add_executable(dsaa-calibrate main.cpp)
target_link_libraries(dsaa-calibrate PRIVATE dsaa_calibration dsaa_config opencv_imgcodecs)
set_target_properties(dsaa-calibrate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The simulated session end to end through the tool, its output through the camera config loader
# and through dsaa-batch's EO answers.
if(TARGET dsaa_camera_settings)
  dsaa_test(test_calibrate_tool SOURCES test/test_calibrate_tool.cpp
            DEPS dsaa_calibration dsaa_camera_settings TIMEOUT 600)
  if(TARGET test_calibrate_tool)
    add_dependencies(test_calibrate_tool dsaa-calibrate)
    if(TARGET dsaa-batch)
      add_dependencies(test_calibrate_tool dsaa-batch)
    endif()
  endif()
endif()
