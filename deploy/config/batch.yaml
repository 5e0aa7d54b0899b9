# dsaa-batch (docs/batch.md): the whole chain in one process, no DDS, simulated time.
# The sensor, tracker, detector and avoidance settings come from the services' own configs
# listed under `sources`, so batch and the multi-process system run with the same figures.
batch:
  seed: 1                    # run seed; each encounter's seeds derive from it and its name
  truth_rate_hz: 50          # scenario truth and navigation rate
  report_rate_hz: 10         # tracker reports / EO cue checks / avoidance (fusion.report_rate_hz overrides)
  camera_frame_rate_hz: 10   # renderer frame index = round(t * rate) (noise pattern per frame)
  closed_loop: true          # the own-ship flies the avoidance commands (autopilot model)
sources:
  navigation: navigation.yaml
  radar_sim: radar_sim.yaml
  fusion: fusion.yaml
  eo_detection: eo_detection.yaml
  avoidance: avoidance.yaml
  scene_projector: scene_projector.yaml
  evaluation: evaluation.yaml  # gates, scored tracks, EO scoring: the same file as dsaa-report's
