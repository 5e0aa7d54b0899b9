# Vendor interop (issue 12): Eclipse Cyclone DDS (Debian's cyclonedds-dev / cyclonedds-tools) as a
# foreign participant on the bus. Cyclone's C types are generated from idl/ by its idlc at build
# time, into the build tree only (never committed), like fastddsgen's.
find_package(CycloneDDS REQUIRED)
find_program(CYCLONE_IDLC idlc REQUIRED)
set(_cyc_dir ${CMAKE_CURRENT_BINARY_DIR}/cyclone_gen)
file(MAKE_DIRECTORY ${_cyc_dir})
set(_cyc_sources)
foreach(_idl ${DSAA_IDLS})
  set(_in ${CMAKE_SOURCE_DIR}/idl/${_idl}.idl)
  add_custom_command(
    OUTPUT ${_cyc_dir}/${_idl}.c ${_cyc_dir}/${_idl}.h
    COMMAND ${CYCLONE_IDLC} -x final -I ${CMAKE_SOURCE_DIR}/idl -o ${_cyc_dir} ${_in}
    DEPENDS ${_in}
    COMMENT "idlc (Cyclone DDS): ${_idl}.idl"
    VERBATIM)
  list(APPEND _cyc_sources ${_cyc_dir}/${_idl}.c)
endforeach()
add_library(dsaa_msgs_cyclone STATIC ${_cyc_sources})
target_include_directories(dsaa_msgs_cyclone PUBLIC ${_cyc_dir})
target_link_libraries(dsaa_msgs_cyclone PUBLIC CycloneDDS::ddsc)
target_compile_options(dsaa_msgs_cyclone PRIVATE -w)

add_executable(dsaa-cyclone-probe cyclone_probe.cpp)
target_link_libraries(dsaa-cyclone-probe PRIVATE dsaa_msgs_cyclone)

# Drives the probe from the tests: its spec from the bus catalogue, its Cyclone config, its output.
dsaa_library(dsaa_cyclone_probe_support SOURCES probe_support.cpp DEPS dsaa_test_support dsaa_bus_types)
target_include_directories(dsaa_cyclone_probe_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# The whole main topology in a network namespace with Cyclone participants on the bus: no packet
# off the loopback, no service death, Cyclone's counts equal the recorder's, latched values reach
# late joiners, a Cyclone GcsCommand is accepted. RUN_SERIAL: a whole topology on 2 cores.
dsaa_test(test_bus_boundaries SOURCES test_bus_boundaries.cpp
  DEPS dsaa_cyclone_probe_support dsaa_recording dsaa_runtime TIMEOUT 480 LABELS integration multiprocess)
if(TARGET test_bus_boundaries)
  add_dependencies(test_bus_boundaries dsaa-cyclone-probe dsaa-launch recorder gcs_gateway radar navigation fusion
                   avoidance eo_detection camera scene_projector radar_sim scenario)
  # Its GigE cameras live on the namespace's own loopback: no lock with the camera tests needed.
  # DSAA_DDS_SECURITY off: Debian's Cyclone DDS has no security plugins, and this test is about
  # Cyclone reading and commanding the services (docs/security.md, "Foreign participants").
  set_tests_properties(test_bus_boundaries PROPERTIES RUN_SERIAL TRUE ENVIRONMENT DSAA_DDS_SECURITY=off)
endif()

# The crash of issue 12 in seconds: two Cyclone readers of a latched topic, one writer in-process.
dsaa_test(test_cyclone_latched SOURCES test_cyclone_latched.cpp
  DEPS dsaa_cyclone_probe_support dsaa_runtime TIMEOUT 120 LABELS integration multiprocess)
if(TARGET test_cyclone_latched)
  add_dependencies(test_cyclone_latched dsaa-cyclone-probe)
endif()

# Every catalogue topic's deploy QoS: writer, consumer and recorder profiles match; liveliness
# and deadline as docs/qos.md says (issue 14, "liveliness and deadline QoS on every stream").
dsaa_test(test_qos_profiles SOURCES test_qos_profiles.cpp DEPS dsaa_test_support dsaa_runtime dsaa_bus_types TIMEOUT 60 LABELS interop)
