# IDL -> C++ with fastddsgen at build time, into the build tree only (never committed).
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(DSAA_IDLS Header Navigation Radar Camera Eo Tracks Avoid Gcs Health Sim)
set(DSAA_IDLS ${DSAA_IDLS} PARENT_SCOPE)  # tests/interop generates the Cyclone DDS types from the same files
set(_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen/dsaa_msgs)
file(MAKE_DIRECTORY ${_gen_dir})
set(_gen_sources)
set(_idl_files)
foreach(_idl ${DSAA_IDLS})
  list(APPEND _idl_files ${CMAKE_CURRENT_SOURCE_DIR}/${_idl}.idl)
  list(APPEND _gen_sources ${_gen_dir}/${_idl}.cxx ${_gen_dir}/${_idl}PubSubTypes.cxx)
endforeach()
add_custom_command(
  OUTPUT ${_gen_sources}
  COMMAND ${FASTDDSGEN} -cs -replace -d ${_gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${_idl_files} > ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen.log
  DEPENDS ${_idl_files}
  COMMENT "fastddsgen: generating DDS types from idl/"
  VERBATIM)
add_library(dsaa_msgs STATIC ${_gen_sources})
target_include_directories(dsaa_msgs PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_link_libraries(dsaa_msgs PUBLIC fastrtps fastcdr)
target_compile_options(dsaa_msgs PRIVATE -w)
