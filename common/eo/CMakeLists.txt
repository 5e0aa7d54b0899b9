# The EO answer to a radar cue, shared by the eo_detection service and dsaa-batch (docs/eo_detection.md).
dsaa_library(dsaa_eo
  SOURCES src/processor.cpp
  DEPS dsaa_core dsaa_config dsaa_vision dsaa_tracking opencv_core)
dsaa_test(test_eo_processor SOURCES test/test_processor.cpp DEPS dsaa_eo)
dsaa_benchmark(bench_eo_processor SOURCES bench/bench_processor.cpp DEPS dsaa_eo)
