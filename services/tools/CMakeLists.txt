# Command-line tools (dsaa-daa, dsaa-eo-eval, dsaa-report, dsaa-batch, render_montage): the same
# libraries as the services, no DDS unless the tool needs it.
file(GLOB _tool_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _tool_dirs)
foreach(_d ${_tool_dirs})
  get_filename_component(_n ${_d} NAME)
  if(EXISTS ${_d}/CMakeLists.txt)
    add_subdirectory(${_n})
  endif()
endforeach()
