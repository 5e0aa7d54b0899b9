dsaa_library(dsaa_render
  SOURCES src/aircraft.cpp src/atmosphere.cpp src/scene.cpp src/renderer.cpp src/clip_statistics.cpp src/truth_scene.cpp
  DEPS dsaa_core dsaa_config dsaa_vision dsaa_sim opencv_core opencv_imgproc opencv_videoio)
# The row loops of the renderer are written to vectorise (src/fast_math.hpp): -O3 turns the
# vectoriser on, -fno-math-errno lets sqrt vectorise (errno is never read), -fno-trapping-math
# lets selects be if-converted (no FP trap is ever enabled), -fno-thread-jumps keeps the clamps
# of the AVX2 clones if-convertible (jump threading merges them into PHIs the vectoriser
# refuses). No fast-math: every
# operation stays IEEE, so a pixel is the same in a window and in the full frame.
set_source_files_properties(src/renderer.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math;-fno-thread-jumps")

dsaa_test(test_render_hash_noise SOURCES test/test_hash_noise.cpp DEPS dsaa_render)
dsaa_test(test_render_fast_math SOURCES test/test_fast_math.cpp DEPS dsaa_render)
dsaa_test(test_render_aircraft SOURCES test/test_aircraft.cpp DEPS dsaa_render)
dsaa_test(test_render_atmosphere SOURCES test/test_atmosphere.cpp DEPS dsaa_render)
dsaa_test(test_render_scene SOURCES test/test_scene.cpp DEPS dsaa_render)
dsaa_test(test_render_renderer SOURCES test/test_renderer.cpp DEPS dsaa_render TIMEOUT 300)
dsaa_test(test_render_reference SOURCES test/test_reference.cpp test/reference_renderer.cpp DEPS dsaa_render TIMEOUT 300)
dsaa_test(test_render_clip_statistics SOURCES test/test_clip_statistics.cpp DEPS dsaa_render TIMEOUT 300)

dsaa_benchmark(bench_render SOURCES bench/bench_render.cpp test/reference_renderer.cpp DEPS dsaa_render)

dsaa_test(test_render_truth_scene SOURCES test/test_truth_scene.cpp DEPS dsaa_render)
