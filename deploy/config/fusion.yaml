# fusion — multi-sensor tracker (services/fusion/README.md, docs/fusion.md).
service: {name: fusion}
dds: {domain_id: 0, qos_file: ../qos/dsaa_qos.xml}
health: {period_s: 1.0}
log: {level: info}
fusion:
  report_rate_hz: 10          # dsaa/tracks rate; EO cues are checked at the same rate
  camera_hint: ""             # EoRequest.camera_hint ("" lets eo_detection choose)
  max_nav_age_s: 0.5          # navigation older than this (wall clock) -> DEGRADED
tracker:
  motion_model: white_jerk    # white_jerk | singer
  jerk_psd_m2ps5: 0.5         # white jerk power spectral density
  singer_tau_s: 20            # singer manoeuvre time constant
  singer_sigma_accel_mps2: 3  # singer stationary acceleration 1-sigma
  gate_probability: 0.99      # chi-square gate (radar 3 dof, EO 2 dof)
  confirm_hits: 3             # firm after 3 detections ...
  confirm_window_scans: 5     # ... in 5 radar scans (thesis 3.3)
  max_misses_firm: 4          # firm track deleted after this many scans without a plot
  max_position_sigma_m: 1500  # ... or when its largest position sigma exceeds this
  init_velocity_sigma_mps: 80 # one-plot initiation: relative velocity prior 1-sigma
  init_accel_sigma_mps2: 3    # ... and intruder acceleration prior
  oosm_window_s: 3.0          # late measurements up to this old are fused in time order
  oosm_max_entries: 64
  nav_history_s: 10           # navigation kept for attitude at each sample time
  nav_max_extrapolation_s: 0.25
  eo_request_rate_hz: 5       # EO cues per firm track [2, 10]
  fuse_eo: true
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
