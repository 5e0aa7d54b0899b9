# fusion — multi-sensor tracker (services/fusion/README.md, docs/fusion.md).
service: {name: fusion}
dds: {domain_id: 0, qos_file: ../qos/dsaa_qos.xml}
health: {period_s: 1.0}
log: {level: info}
fusion:
  report_rate_hz: 10          # dsaa/tracks rate; EO cues are checked at the same rate
  camera_hint: ""             # EoRequest.camera_hint ("" lets eo_detection choose)
  max_nav_age_s: 0.5          # navigation older than this (wall clock) -> DEGRADED
  eo_answer_timeout_s: 2.0    # EO requests waiting this long with no answer of any kind -> DEGRADED "EO not answering"
  radar_timeout_s: 3.0        # no radar scan for this long -> DEGRADED
tracker:
  motion_model: imm           # white_jerk | singer (one model, the three keys below) | imm (the modes of imm_modes)
  jerk_psd_m2ps5: 0.5         # white jerk power spectral density
  singer_tau_s: 20            # singer manoeuvre time constant
  singer_sigma_accel_mps2: 3  # singer stationary acceleration 1-sigma
  imm_modes:                  # imm: each mode a white_jerk or singer model (docs/fusion.md "Dynamics")
    - {model: singer, singer_tau_s: 2, singer_sigma_accel_mps2: 0.5, mean_sojourn_s: 7, initial_probability: 0.5}   # quiet: ~ constant velocity
    - {model: singer, singer_tau_s: 5, singer_sigma_accel_mps2: 4, vertical_noise_scale: 0.06, mean_sojourn_s: 10, initial_probability: 0.5}  # manoeuvring: turns to ~0.4 g, climbs 1 m/s^2
  vertical_noise_scale: 0.1   # down-axis process noise = this x the horizontal (aircraft turn more than they climb)
  gate_probability: 0.99      # chi-square gate (radar 3 dof, EO 2 dof)
  confirm_hits: 3             # firm after 3 detections ...
  confirm_window_scans: 5     # ... in 5 radar scans (thesis 3.3)
  max_misses_firm: 4          # firm track deleted after this many scans without a plot
  max_position_sigma_m: 1500  # ... or when its largest position sigma exceeds this
  use_track_score: true       # confirmation also needs a track score (log-likelihood ratio) ...
  confirm_min_score: 8.0      # ... of at least this [nats]; refuses false tracks in dense clutter
  confirm_max_speed_mps: 150  # ... and an intruder ground speed (relative + own-ship velocity) at most this ...
  confirm_max_vertical_speed_mps: 15  # ... and a climb or descent rate at most this (else deferred)
  detection_probability: 0.9  # P_D in the score (hit: ln P_D - d2/2 - ln det(2 pi S)/2 - ln lambda; miss: ln(1 - P_D P_G))
  clutter_min_plots_per_scan: 1.0  # floor of the clutter density estimate (false plots per scan over the volume)
  clutter_smoothing_scans: 10 # the per-scan estimate (plots no firm track took / volume) is averaged over this many scans
  surveillance_azimuth_deg: 110   # half-width of the radar field of regard: volume = range x azimuth x elevation span
  surveillance_elevation_deg: 15  # half-height
  init_velocity_prior: relative  # one-plot initiation: zero-mean prior on the relative velocity | intruder (its own velocity)
  init_velocity_sigma_mps: 50 # ... 1-sigma on each horizontal axis
  init_vertical_velocity_sigma_mps: 5  # ... and on the vertical one
  attitude_floor: true        # position across the LOS never below what the attitude sigma makes there (bias, not white)
  heading_white_sigma_deg: 0.02  # heading: only this white part in R; the rest (bias, drift) turns radar and cameras alike, added to the reports (docs/fusion.md "Heading split")
  heading_drift_sigma_deg: 0.3   # ... its slow drift walks the line of sight in the prediction (PSD 2 sigma^2 / tau; chosen on the odd NRC intercepts)
  heading_drift_tau_s: 20
  fuse_range_rate: true       # Doppler range rate into the velocity (with the modes above, chosen with it: docs/fusion.md "Range rate")
  init_accel_sigma_mps2: 0.5  # ... and intruder acceleration prior
  oosm_window_s: 3.0          # late measurements up to this old are fused in time order
  oosm_max_entries: 64
  nav_history_s: 10           # navigation kept for attitude at each sample time
  nav_max_extrapolation_s: 0.25
  time_jump_back_s: 1.0       # a nav sample this much older than the newest: the clock stepped back, tracking restarts
  time_jump_forward_s: 30     # ... or this much newer (a longer nav outage is not a step: docs/fusion.md "Time base steps")
  eo_request_rate_hz: 5       # EO cues per firm track [2, 10]
  fuse_eo: true
  eo_acquisition: true        # without EO lock an answer is held until the next one corroborates it (thesis 6.2)
  eo_lock_timeout_s: 1.0      # no lock: no EO fused on the track for this long ...
  eo_lock_max_sigma_deg: 0.5  # ... or its predicted angular sigma above this
  eo_corroboration_window_s: 0.5     # the corroborating answer must come within this time of the held one
  eo_corroboration_probability: 0.99 # chi-square (2 dof) on the difference of the two residuals
  eo_corroboration_rate_dps: 1.0     # angle-rate allowance: adds (rate * dt)^2 to that test
  eo_unlock_radar_scans: 3    # radar plots outside the gate of an EO-locked track this many scans -> lock dropped (0: off)
  estimate_radar_bias: true   # radar-minus-EO residuals -> residual radar/AHRS misalignment
  correct_radar_bias: false   # subtract the estimate from plots once valid
  bias_max_eo_age_s: 0.5
  bias_min_eo_updates: 5
  bias_min_samples: 50
  min_range_m: 1
  max_range_m: 20000
topics:
  radar_plots: dsaa/radar/plots
  eo_measurements: dsaa/eo/measurements
  nav_state: dsaa/nav/state
  tracks: dsaa/tracks
  eo_requests: dsaa/eo/requests
