dsaa_library(dsaa_radar
  SOURCES src/protocol.cpp src/radar_model.cpp src/tcp.cpp
  DEPS dsaa_core dsaa_config)

dsaa_test(test_radar_protocol SOURCES test/test_protocol.cpp DEPS dsaa_radar)
dsaa_test(test_radar_model SOURCES test/test_radar_model.cpp DEPS dsaa_radar)
dsaa_test(test_radar_tcp SOURCES test/test_tcp.cpp DEPS dsaa_radar TIMEOUT 60)

dsaa_benchmark(bench_radar SOURCES bench/bench_radar.cpp DEPS dsaa_radar)
