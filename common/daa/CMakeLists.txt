dsaa_library(dsaa_daa SOURCES src/daa_file.cpp src/unit_strings.cpp DEPS dsaa_core)
dsaa_test(test_daa_file SOURCES test/test_daa_file.cpp DEPS dsaa_daa)
dsaa_test(test_daa_unit_strings SOURCES test/test_unit_strings.cpp DEPS dsaa_daa)
