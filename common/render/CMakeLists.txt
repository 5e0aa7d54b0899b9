dsaa_library(dsaa_render
  SOURCES src/aircraft.cpp src/atmosphere.cpp src/scene.cpp src/renderer.cpp src/clip_statistics.cpp
  DEPS dsaa_core dsaa_config dsaa_vision opencv_core opencv_imgproc opencv_videoio)

dsaa_test(test_render_hash_noise SOURCES test/test_hash_noise.cpp DEPS dsaa_render)
dsaa_test(test_render_aircraft SOURCES test/test_aircraft.cpp DEPS dsaa_render)
dsaa_test(test_render_atmosphere SOURCES test/test_atmosphere.cpp DEPS dsaa_render)
dsaa_test(test_render_scene SOURCES test/test_scene.cpp DEPS dsaa_render)
dsaa_test(test_render_renderer SOURCES test/test_renderer.cpp DEPS dsaa_render TIMEOUT 300)
dsaa_test(test_render_clip_statistics SOURCES test/test_clip_statistics.cpp DEPS dsaa_render TIMEOUT 300)

dsaa_benchmark(bench_render SOURCES bench/bench_render.cpp DEPS dsaa_render)

