# dsaa-batch (docs/batch.md): the whole chain in one process, no DDS, simulated time.
# The sensor, tracker, detector and avoidance settings come from the services' own configs
# listed under `sources`, so batch and the multi-process system run with the same figures.
batch:
  seed: 1                    # run seed; each encounter's seeds derive from it and its name
  truth_rate_hz: 50          # scenario truth and navigation rate
  report_rate_hz: 10         # tracker reports / EO cue checks / avoidance (fusion.report_rate_hz overrides)
  camera_frame_rate_hz: 10   # renderer frame index = round(t * rate) (noise pattern per frame)
  eo_tolerance_deg: 0.5      # a DETECTED answer within this of the truth LOS is correct
  radar_range_gate_m: 300    # radar plot -> intruder association for the radar angle error
  radar_angle_gate_deg: 6
  track_gate_m: 500          # firm track -> intruder association for the fused angle error
  closed_loop: true          # the own-ship flies the avoidance commands (autopilot model)
sources:
  navigation: navigation.yaml
  radar_sim: radar_sim.yaml
  fusion: fusion.yaml
  eo_detection: eo_detection.yaml
  avoidance: avoidance.yaml
  scene_projector: scene_projector.yaml
