# dsaa_gige: GigE Vision device server (Aravis fake camera) and capture client. No DDS.
dsaa_library(dsaa_gige
  SOURCES src/pixel_format.cpp src/timestamp_mapper.cpp src/device_server.cpp src/capture_client.cpp
  DEPS dsaa_core PkgConfig::ARAVIS Threads::Threads)

dsaa_test(test_gige_pixel_format SOURCES test/test_pixel_format.cpp DEPS dsaa_gige)
dsaa_test(test_gige_timestamp_mapper SOURCES test/test_timestamp_mapper.cpp DEPS dsaa_gige)
dsaa_test(test_gige_link_assessment SOURCES test/test_link_assessment.cpp DEPS dsaa_gige)
# Streams over loopback GigE Vision (GVCP port 3956 on 127.0.0.1): never two at once.
dsaa_test(test_gige_loopback SOURCES test/test_loopback.cpp DEPS dsaa_gige TIMEOUT 180)
if(TARGET test_gige_loopback)
  set_tests_properties(test_gige_loopback PROPERTIES RESOURCE_LOCK gige_loopback)
endif()

dsaa_benchmark(bench_gige_capture SOURCES bench/bench_capture.cpp DEPS dsaa_gige)
