# Pipeline: the whole DSAA chain in one process without DDS, for dsaa-batch (docs/batch.md).
dsaa_library(dsaa_pipeline
  SOURCES src/pipeline.cpp src/render_frame_source.cpp
  DEPS dsaa_core dsaa_config dsaa_sim dsaa_radar dsaa_tracking dsaa_render dsaa_vision dsaa_eo dsaa_avoid dsaa_autopilot dsaa_evaluation)
dsaa_test(test_pipeline SOURCES test/test_pipeline.cpp DEPS dsaa_pipeline TIMEOUT 600 LABELS batch)
dsaa_test(test_eo_parity SOURCES test/test_eo_parity.cpp DEPS dsaa_pipeline TIMEOUT 300)
dsaa_test(test_eo_rendered_sky SOURCES test/test_eo_rendered_sky.cpp DEPS dsaa_pipeline TIMEOUT 300)
