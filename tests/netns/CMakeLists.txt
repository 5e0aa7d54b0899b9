dsaa_test(test_netns_split SOURCES test_netns_split.cpp
  DEPS dsaa_test_support dsaa_runtime TIMEOUT 180 LABELS integration OWN_MAIN)
