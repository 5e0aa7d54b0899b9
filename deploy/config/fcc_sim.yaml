# fcc_sim — the flight control computer's end of the CAN catalogue (services/fcc_sim/README.md, docs/can.md).
service: {name: fcc_sim}
dds: {domain_id: 0, qos_file: ../qos/dsaa_qos.xml}
health: {period_s: 1.0}
fcc_sim:
  interface: can0
  reconnect_s: 0.2
  error_frames: true
  filters:                  # the RTT's identifiers 0x000-0x0FF and 0x200-0x2FF
    - {id: 0x000, mask: 0x700}
    - {id: 0x200, mask: 0x700}
  source: truth             # truth (dsaa/sim/truth + AHRS/GPS error models) | circuit (built-in level circle)
  rate_hz: 50               # NAV frames' period (20 ms)
  seed: 7
  circuit: {lat_deg: 41.03, lon_deg: 13.94, alt_m: 1500, radius_m: 3000, speed_mps: 60}
  log_first_rejects: 20
  errors:                   # as deploy/config/navigation.yaml
    attitude_bias_sigma_deg: 0.1
    heading_bias_sigma_deg: 0.2
    attitude_gm_sigma_deg: 0.1
    attitude_gm_tau_s: 20
    attitude_white_sigma_deg: 0.02
    magnetic_declination_deg: 3.0
    gps_horizontal_sigma_m: 1.5
    gps_vertical_sigma_m: 3.0
    gps_tau_s: 60
    gps_white_sigma_m: 0.3
    velocity_white_sigma_mps: 0.05
    gyro_white_sigma_deg_s: 0.1
    accel_white_sigma_mps2: 0.05
topics:
  truth: dsaa/sim/truth
