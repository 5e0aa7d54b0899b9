# Multi-process fault tests of the radar link (loopback only, bounded time).
if(TARGET test_radar_faults)
  return()
endif()
dsaa_test(test_radar_faults SOURCES test_radar_faults.cpp DEPS dsaa_runtime dsaa_radar dsaa_process
  TIMEOUT 240 LABELS multiprocess)
if(TARGET test_radar_faults)
  add_dependencies(test_radar_faults radar radar_sim)
endif()
