# The evaluation definition (docs/evaluation.md, "The evaluation definition"), read by dsaa-report
# (--config, this file by default) and by dsaa-batch (batch.yaml sources.evaluation): one
# definition for the recordings of the multi-process system and for the batch chain.
evaluation:
  radar_range_gate_m: 300    # a radar plot is useful within this range of an intruder's truth...
  radar_angle_gate_deg: 6    # ...and this angle of its line of sight (3.5 x the 1.7 deg radar sigma)
  track_gate_m: 500          # a scored track follows the intruder within this mean distance
  score_coasting: false      # scored tracks: FIRM only (true: COASTING too)
  eo_aided_window_s: 1.0     # a scored sample is EO-aided with an EO update at most this old
  eo_tolerance_deg: 0.5      # a DETECTED answer within this of the cued intruder's truth LOS is correct
  eo_cue_gate_deg: 10        # the cued intruder: the nearest to the cue within this (farther: a clutter cue)
  eo_near_range_m: 3000      # the "within 3 km" subset of the EO shares (dsaa-batch eo_*_3km columns)
