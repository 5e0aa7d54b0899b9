dsaa_library(dsaa_daa SOURCES src/daa_file.cpp src/units.cpp DEPS dsaa_core)
dsaa_test(test_daa_file SOURCES test/test_daa_file.cpp DEPS dsaa_daa)
dsaa_test(test_daa_units SOURCES test/test_units.cpp DEPS dsaa_daa)
