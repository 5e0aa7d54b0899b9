dsaa_library(dsaa_config SOURCES src/config.cpp DEPS yaml-cpp dsaa_core)
dsaa_test(test_config SOURCES test/test_config.cpp DEPS dsaa_config)
