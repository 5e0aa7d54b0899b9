# Recording: the SQLite schema of a DSAA recording, a batching writer thread and a reader.
# DDS-free: CDR bytes in, CDR bytes out (services/recorder and services/replay hold the types).
dsaa_library(dsaa_recording SOURCES src/recording.cpp DEPS PkgConfig::SQLITE3 Threads::Threads)

dsaa_test(test_recording SOURCES test/test_recording.cpp DEPS dsaa_recording)
dsaa_benchmark(bench_recording SOURCES bench/bench_recording.cpp DEPS dsaa_recording)
