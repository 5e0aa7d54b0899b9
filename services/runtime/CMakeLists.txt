# Service runtime: the only library (besides dsaa_msgs) that knows Fast DDS. Every service links it.
dsaa_library(dsaa_process SOURCES src/process.cpp src/proc_stats.cpp DEPS Threads::Threads)
dsaa_library(dsaa_runtime
  SOURCES src/service.cpp src/participant.cpp src/health.cpp src/args.cpp
  DEPS dsaa_msgs dsaa_config dsaa_core dsaa_process spdlog::spdlog fastrtps fastcdr Threads::Threads)
target_compile_definitions(dsaa_runtime PRIVATE DSAA_DEFAULT_QOS_FILE="${CMAKE_SOURCE_DIR}/deploy/qos/dsaa_qos.xml"
  DSAA_DEFAULT_SECURITY_DIR="${CMAKE_SOURCE_DIR}/deploy/secrets/dds")

# dsaa/sim/truth <-> sim::TruthSample (scenario, radar_sim, scene_projector).
dsaa_library(dsaa_truth_convert SOURCES src/truth_convert.cpp DEPS dsaa_msgs dsaa_sim)
# dsaa/nav/state, dsaa/radar/plots, dsaa/tracks as their producers write them (navigation,
# radar, fusion; the track status for avoidance too).
dsaa_library(dsaa_sensor_convert SOURCES src/sensor_convert.cpp DEPS dsaa_msgs dsaa_sim dsaa_radar dsaa_tracking)

dsaa_test(test_runtime_process SOURCES test/test_process.cpp DEPS dsaa_process)
dsaa_test(test_runtime_dds SOURCES test/test_runtime_dds.cpp DEPS dsaa_runtime TIMEOUT 60)
