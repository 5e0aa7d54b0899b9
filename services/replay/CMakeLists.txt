# dsaa-replay — republishes a recording on DDS (README.md).
add_executable(dsaa-replay main.cpp)
target_link_libraries(dsaa-replay PRIVATE dsaa_runtime dsaa_recording dsaa_bus_types)
target_compile_definitions(dsaa-replay PRIVATE DSAA_REPLAY_DEFAULT_CONFIG="${CMAKE_SOURCE_DIR}/deploy/config/replay.yaml")
