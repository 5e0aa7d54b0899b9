# gcs_gateway — MAVLink v2 ground link and web monitor (websocketpp + standalone asio, header-only).
find_path(WEBSOCKETPP_INCLUDE websocketpp/server.hpp REQUIRED)
find_path(ASIO_INCLUDE asio.hpp REQUIRED)

# The page, with d3 vendored from node_modules into the build tree (never committed).
set(GCS_WEB_SRC ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(GCS_WEB_OUT ${CMAKE_BINARY_DIR}/share/gcs_web)
set(GCS_D3 ${GCS_WEB_SRC}/node_modules/d3/dist/d3.min.js)
find_program(NPM npm)
if(NOT EXISTS ${GCS_D3} AND NPM)
  message(STATUS "gcs_gateway: npm ci in services/gcs_gateway/web (d3 for the monitor page)")
  execute_process(COMMAND ${NPM} ci --no-audit --no-fund --loglevel=error WORKING_DIRECTORY ${GCS_WEB_SRC}
                  RESULT_VARIABLE _npm_rc OUTPUT_QUIET)
endif()
set(GCS_WEB_FILES index.html monitor.js monitor.css)
set(_web_outputs)
foreach(_f ${GCS_WEB_FILES})
  add_custom_command(OUTPUT ${GCS_WEB_OUT}/${_f}
    COMMAND ${CMAKE_COMMAND} -E copy ${GCS_WEB_SRC}/${_f} ${GCS_WEB_OUT}/${_f}
    DEPENDS ${GCS_WEB_SRC}/${_f} VERBATIM)
  list(APPEND _web_outputs ${GCS_WEB_OUT}/${_f})
endforeach()
if(EXISTS ${GCS_D3})
  add_custom_command(OUTPUT ${GCS_WEB_OUT}/vendor/d3.min.js
    COMMAND ${CMAKE_COMMAND} -E copy ${GCS_D3} ${GCS_WEB_OUT}/vendor/d3.min.js
    DEPENDS ${GCS_D3} VERBATIM)
  list(APPEND _web_outputs ${GCS_WEB_OUT}/vendor/d3.min.js)
else()
  message(WARNING "gcs_gateway: ${GCS_D3} missing (run scripts/setup.sh): the monitor page will not draw")
endif()
add_custom_target(gcs_web ALL DEPENDS ${_web_outputs})

# The web monitor's server and its request rules (web_policy: no sockets), a library of their
# own so the tests drive the real server.
add_library(dsaa_gcs_web STATIC web_policy.cpp web_server.cpp)
target_include_directories(dsaa_gcs_web PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${WEBSOCKETPP_INCLUDE} ${ASIO_INCLUDE})
target_compile_definitions(dsaa_gcs_web PRIVATE ASIO_STANDALONE)
target_link_libraries(dsaa_gcs_web PUBLIC spdlog::spdlog dsaa_core Threads::Threads)

add_executable(gcs_gateway main.cpp gateway.cpp gateway_config.cpp udp_link.cpp)
target_include_directories(gcs_gateway PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${WEBSOCKETPP_INCLUDE} ${ASIO_INCLUDE})
target_compile_definitions(gcs_gateway PRIVATE ASIO_STANDALONE DSAA_GCS_WEB_ROOT="${GCS_WEB_OUT}")
target_link_libraries(gcs_gateway PRIVATE dsaa_gcs_web dsaa_runtime dsaa_mavlink Threads::Threads)
add_dependencies(gcs_gateway gcs_web)

# Integration tests (tests/gcs): a C++ DDS driver feeds the gateway realistic samples and
# records what reaches dsaa/gcs/commands; node-mavlink plays the GCS; playwright-core drives
# the page in Debian's chromium. Loopback only.
set(GCS_TESTS_DIR ${CMAKE_SOURCE_DIR}/tests/gcs)
if(DSAA_BUILD_TESTS AND EXISTS ${GCS_TESTS_DIR}/gcs_test_driver.cpp)
  add_executable(gcs_test_driver ${GCS_TESTS_DIR}/gcs_test_driver.cpp)
  target_link_libraries(gcs_test_driver PRIVATE dsaa_runtime Threads::Threads)
  set_target_properties(gcs_test_driver PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  find_program(NODE node)
  if(NOT EXISTS ${GCS_TESTS_DIR}/node_modules/node-mavlink AND NPM)
    execute_process(COMMAND ${NPM} ci --no-audit --no-fund --loglevel=error WORKING_DIRECTORY ${GCS_TESTS_DIR}
                    RESULT_VARIABLE _npm_rc OUTPUT_QUIET)
  endif()
  if(NODE AND EXISTS ${GCS_TESTS_DIR}/node_modules/node-mavlink)
    set(_args --gateway $<TARGET_FILE:gcs_gateway> --driver $<TARGET_FILE:gcs_test_driver>
              --qos ${CMAKE_SOURCE_DIR}/deploy/qos/dsaa_qos.xml --work ${CMAKE_BINARY_DIR}/gcs_test)
    add_test(NAME test_gcs_mavlink_link COMMAND ${NODE} ${GCS_TESTS_DIR}/test_mavlink_link.mjs ${_args} --domain 71)
    set_tests_properties(test_gcs_mavlink_link PROPERTIES TIMEOUT 120 LABELS "gcs;integration")
    if(EXISTS ${GCS_TESTS_DIR}/test_monitor_page.mjs)
      # The screenshot goes to the test's work folder (tests never write into the source tree);
      # docs/gcs.md says how to refresh docs/images/gcs_monitor.png with it.
      add_test(NAME test_gcs_monitor_page COMMAND ${NODE} ${GCS_TESTS_DIR}/test_monitor_page.mjs ${_args} --domain 72)
      set_tests_properties(test_gcs_monitor_page PROPERTIES TIMEOUT 180 LABELS "gcs;integration")
    endif()
  else()
    message(WARNING "gcs_gateway: node or tests/gcs/node_modules missing: node tests not registered")
  endif()
endif()

dsaa_test(test_gcs_json_writer SOURCES test/test_json_writer.cpp DEPS Threads::Threads)
if(TARGET test_gcs_json_writer)
  target_include_directories(test_gcs_json_writer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
dsaa_test(test_gcs_web_policy SOURCES test/test_web_policy.cpp DEPS dsaa_gcs_web)
# The real server on loopback, raw sockets: traversal forms, Host/Origin, a bounded fuzz loop.
dsaa_test(test_gcs_web_server SOURCES test/test_web_server.cpp DEPS dsaa_gcs_web LABELS gcs TIMEOUT 180)
# The HTTP requests are also fuzzed (tests/fuzz, target gcs_http; docs/fuzzing.md).
