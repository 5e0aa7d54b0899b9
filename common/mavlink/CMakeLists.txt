# dsaa_mavlink — MAVLink v2 codec for the ground link (DDS-free). SHA-256 for signing from
# OpenSSL (Debian libssl-dev).
find_package(OpenSSL REQUIRED)
dsaa_library(dsaa_mavlink
  SOURCES src/messages.cpp src/frame.cpp src/signing.cpp src/telemetry.cpp src/uplink.cpp
  DEPS dsaa_core OpenSSL::Crypto)

dsaa_test(test_mavlink_crc SOURCES test/test_crc.cpp DEPS dsaa_mavlink)
dsaa_test(test_mavlink_frame SOURCES test/test_frame.cpp DEPS dsaa_mavlink)
dsaa_test(test_mavlink_messages SOURCES test/test_messages.cpp DEPS dsaa_mavlink)
dsaa_test(test_mavlink_signing SOURCES test/test_signing.cpp DEPS dsaa_mavlink)
dsaa_test(test_mavlink_telemetry SOURCES test/test_telemetry.cpp DEPS dsaa_mavlink)
dsaa_test(test_mavlink_uplink SOURCES test/test_uplink.cpp DEPS dsaa_mavlink)

dsaa_benchmark(bench_mavlink SOURCES bench/bench_mavlink.cpp DEPS dsaa_mavlink)
