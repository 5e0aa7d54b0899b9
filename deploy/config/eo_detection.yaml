# eo_detection service (services/eo_detection/README.md) and the EO detector of common/vision
# (docs/eo_detection.md). Every key is validated at start-up; units are in the key names.
service:
  name: eo_detection
log:
  level: info
topics:
  requests: dsaa/eo/requests          # EoRequest in
  measurements: dsaa/eo/measurements  # EoMeasurement out, exactly one per request
  windows: dsaa/eo/windows            # EoWindow out (search-window crops, best effort)
  nav: dsaa/nav/state                 # NavState in (attitude history for motion compensation)

eo_detection:
  max_frame_age_s: 1.0         # a frame older (or newer) than this from the request time is not used (the HIL projector stamps the time its scene shows: its 1280x960 renders lag 0.3-0.75 s on 2 cores; a fresh IR frame must not win over the panchromatic for that)
  frame_history: 18            # frames kept per camera: the one nearest the request time, and the older ones the small-target stage integrates (detector.small_target.max_frames)
  publish_windows: true
  dark_window_mean: 25         # [-] 8-bit mean: a visible window darker than this hands over to IR
  target_altitude_m: 1000      # [m] intruder altitude for the haze attenuation of the span filter
  horizon: {band_px: 15, min_elongation: 2, max_angle_deg: 20, span_elongation: 4}  # a segment within band_px of the true horizon, at least min_elongation long along it (within max_angle_deg) is a horizon fragment; a compact one is an aircraft (min_elongation < 0: the band test); within the largest intruder span expected at the cue range it must reach span_elongation
  motion_compensation: true    # rotate the cue from the request's BRF into the frame's (navigation attitude at both times)

# Cameras in order of preference (panchromatic by day, thesis 3.3). The model is used until the
# camera's info (dsaa/camera/<id>/info) arrives, then the info wins.
cameras:
  - id: pan
    modality: panchromatic
    model: {width_px: 1280, height_px: 960, fx_px: 1434.115, fy_px: 1436.389, cx_px: 643.563,
            cy_px: 473.611, skew: 0, k1: -0.240, k2: 0.201, p1: 0.001, p2: 0.002, k3: 0.000,
            alignment: {yaw_deg: 0, pitch_deg: 0, roll_deg: 0}}
  - id: color
    modality: color
    model: {width_px: 1280, height_px: 960, fx_px: 1448.752, fy_px: 1451.470, cx_px: 644.576,
            cy_px: 483.668, skew: 0, k1: -0.236, k2: 0.206, p1: 0.001, p2: 0.001, k3: 0.000,
            alignment: {yaw_deg: 0, pitch_deg: 0, roll_deg: 0}}
  - id: ir_left
    modality: thermal_ir
    model: {width_px: 320, height_px: 240, fx_px: 752.741, fy_px: 757.557, cx_px: 159.5, cy_px: 119.5,
            alignment: {yaw_deg: -12, pitch_deg: 0, roll_deg: 0}}
  - id: ir_right
    modality: thermal_ir
    model: {width_px: 320, height_px: 240, fx_px: 752.741, fy_px: 757.557, cx_px: 159.5, cy_px: 119.5,
            alignment: {yaw_deg: 12, pitch_deg: 0, roll_deg: 0}}

# Detector for the visible cameras. Thesis 6.1 method plus the refinements tuned on
# shared/data/real_aircraft with dsaa-eo-eval (docs/eo_detection.md).
detector:
  technique: edge_labeling
  search_region: {mode: covariance, k_sigma: 3, min_half_width_px: 16, min_half_height_px: 16, target_span_m: 34.3}
  gate_probability: 0.99             # Mahalanobis gate of the competitor check (covariance mode)
  # Candidate screening (docs/eo_detection.md): every candidate is tested before the choice. Seed:
  # its peak gradient >= 3 x the threshold when the cue has no range (with a range, a faint
  # aircraft seen from behind stays: dsaa-batch --builtin chasing); connectivity: grown over the pixels above 0.35 x the
  # threshold (and 2 x the region's gradient noise), a candidate joined to a structure leaving the
  # region is background; a thin bright line with a free end is a contrail, its tip the aircraft.
  screening: {enabled: true, seed_ratio: 3, seed_without_range_only: true, connect_ratio: 0.35, connect_peak_ratio: 0, connect_noise_k: 2,
              contrail: true, line: {min_elongation: 4, max_width_px: 10, end_px: 3, min_ridge: 3}}
  # Small-target stage (docs/eo_detection.md): the noise of a pixel is the median of its annulus's four sides (the
  # horizon's step beside an intruder fills one side only); detect_z 5.75 keeps the margin of 5.5 over the ring's
  # target-free tail (largest |z| 4.98 ring, 5.21 side median: ctest -R test_eo_rendered_sky -V); regions smaller
  # than the 200 x 200 px that threshold was set on seed lower, at the same false-alarm chance per region.
  # Rate bank: when the integration at the cue's assumed rate (zero for a radar-only cue) finds nothing, the 16 frames
  # in 4 groups are summed along 12 image motions up to 5 px/s (0.2 deg/s) over the cue's 2-sigma box; seeded at 5.95,
  # 0.52 over the bank's target-free tail (5.43), the margin detect_z keeps over the integration's. It replaces the
  # single-frame fallback (fallback_extra_z applies only where the bank cannot run).
  # Cue prior: a blob is kept where its peak |z| reaches sqrt(centre_z^2 + d^2), d its Mahalanobis distance to the
  # cue, centre_z the area law at the prior's 2 pi sqrt(det cov) px^2 (a radar-only cue: 5.48 at the cue, 5.84 at 2 sigma;
  # NRC open loop, odd intercepts, seeds 1-3: correct within 3 km 65.2/58.9/58.3 -> 72.1/60.4/69.9 %, false not higher).
  small_target: {max_span_px: 20, filter_sigma_px: 1.0, background_sigma_px: 2.0, guard_half_px: 3, noise_half_px: 16,
                 detect_z: 5.75, extend_z: 3.0, max_frames: 16, integration_window_s: 1.6, min_noise: 0.02, fallback_extra_z: 1.0, fallback_max_range_m: 2000,
                 noise_estimate: side_median, reference_area_px: 40000, cue_prior: true, rate_bank: {max_px_s: 5, step_px_s: 2.5, groups: 4, k_sigma: 2, detect_z: 5.95}}
  sobel_magnitude: l1
  window_width_px: 150
  window_height_px: 100
  window_near_range_m: 350
  sobel_threshold_table:             # thesis 6.1.2: about 42 near to 39 far
    - {range_m: 350, threshold: 42}
    - {range_m: 3000, threshold: 39}
  rayleigh_false_alarm_probability: 1.0e-8
  rayleigh_min_threshold: 10
  binarization_k_sigma: 3
  canny_low: 40
  canny_high: 100
  morphology_kernel_px: 9
  morphology_k_sigma: 4
  sun_detector: true
  sun_saturated_fraction: 0.15
  selection: strongest               # largest sum of gradient magnitude (thesis: largest edge)
  ignore_border_segments: true       # ground, trees, horizon running out of the window
  clutter_ring_px: 4                 # local clutter test: edge share of the 4 px ring around the
  max_clutter_fraction: 0.08         # intruder > 8 % -> texture of trees, ground, fences (border_clutter)
  min_blob_pixels: 8
  merge_gap_px: 3
  comparable_ratio: 0.3
  span_filter: true
  competitor_check: true
  centroid_sigma_px: 1.0
  presmooth_sigma_px: 0
  # tolerance 0.8: the lower bound is 0.2 x the P92 span (~1.9 m), what is left of a VLA seen end-on
  # when its 0.15 m thick wings fall below the threshold (chasing from behind: 583 of 585 cues
  # detected with 0.8, 39 with 0.5; the real clips score the same with either, docs/batch.md).
  span: {min_wingspan_m: 9.3, max_wingspan_m: 34.3, sigma_v0_per_m: 3.9e-4, scale_height_m: 1200,
         tolerance: 0.8, edge_margin_px: 3, min_extent_px: 2, max_window_fraction: 0.8}

# Thermal cameras: the same detector with these keys changed (14-bit counts scaled to 8 bits).
detector_thermal:
  presmooth_sigma_px: 0.7
  # Thermal pixels are noisy and clouds have gradients near the threshold: the growth threshold
  # follows the candidate's own peak (0.3 x), a hot spot is not joined to the cloud it sits in.
  screening: {seed_ratio: 2.8, connect_ratio: 0.5, connect_peak_ratio: 0.3, contrail: false}
  # A region whose gradient noise exceeds 2 x the threshold is searched by intensity (hot spots).
  hot_spot: {min_noise_ratio: 2, polarity: bright, filter_sigma_px: 1.5, background_sigma_px: 3, guard_half_px: 3,
             noise_half_px: 16, detect_z: 5.5, extend_z: 3, min_noise: 0.25}
  intensity_scale_16bit: 0.015565
  saturation_level_16bit: 16383
