# navigation — own-ship navigation state (services/navigation/README.md).
service: {name: navigation}
dds: {domain_id: 0, qos_file: ../qos/dsaa_qos.xml}
health: {period_s: 1.0}
navigation:
  source: simulator         # simulator (truth + AHRS/GPS error models); over CAN: can_bridge instead (docs/can.md)
  rate_hz: 50               # publication rate [Hz]
  seed: 7                   # error-model seed (reproducible runs)
  stale_after_s: 0.5        # source silent this long -> DEGRADED and valid = false
  errors:                   # thesis 3.2.2: AHRS400CC (~0.1 deg), stand-alone GPS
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
  state: dsaa/nav/state
