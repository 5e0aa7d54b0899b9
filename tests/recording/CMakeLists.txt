# Recorder and replay as processes: counts published vs recorded vs replayed (issue 8, section 2).
# Needs the recorder and dsaa-replay executables (build targets recorder dsaa-replay).
dsaa_test(test_record_replay SOURCES test_record_replay.cpp
  DEPS dsaa_test_support dsaa_runtime dsaa_recording dsaa_bus_types TIMEOUT 180 LABELS integration)
if(TARGET test_record_replay)
  add_dependencies(test_record_replay recorder dsaa-replay)
endif()

# dsaa-report on synthetic recordings with known answers, and on one without cameras/tracks.
dsaa_test(test_report SOURCES test_report.cpp
  DEPS dsaa_test_support dsaa_recording dsaa_bus_types dsaa_core yaml-cpp TIMEOUT 120 LABELS integration)
if(TARGET test_report)
  add_dependencies(test_report dsaa-report)
endif()
