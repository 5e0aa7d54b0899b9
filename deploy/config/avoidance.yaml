# avoidance — DO-365 threats and escape manoeuvres (services/avoidance/README.md).
service: {name: avoidance}
dds: {domain_id: 0, qos_file: ../qos/dsaa_qos.xml}
health: {period_s: 1.0}
avoidance:
  rate_hz: 10                      # threat list rate [Hz]
  mode: auto                       # off | advisory | auto (GCS_SET_AVOID_MODE overrides)
  alerting_config: daidalus/DO_365B_SUM.conf   # DAIDALUS .conf or YAML, relative to this file (SUM on the track covariance)
  stale_after_s: 1.0               # tracks / nav older than this -> no decision, DEGRADED
  stale_release_s: 5.0             # an escape is held this long on stale inputs, then released (inactive command)
  min_track_status: coasting       # firm | coasting: weakest track status considered
  decision:
    trigger_level: 2               # 1 preventive, 2 corrective, 3 warning
    release_clear_s: 3.0           # nominal path predicted clear this long before release
    replan_period_s: 1.0
    lost_threat_hold_s: 20.0       # an alerting intruder whose track disappears is dead-reckoned this long
    separation_detector: ""        # "" = trigger level's detector of the default alerter
    maneuver:
      horizon_s: 90
      step_s: 0.5
      tail_s: 30
      track_step_deg: 5
      max_track_change_deg: 120
      flight_path_step_deg: 1
      speed_step_mps: 5
      use_track: true
      use_flight_path: true
      use_speed: true
      combine: true
      track_scale_deg: 30          # cost = |dtrack|/30 deg + |dgamma|/5 deg + |dV|/10 m/s
      flight_path_scale_deg: 5
      speed_scale_mps: 10
      left_turn_penalty: 0.01
      separation_margin: 1.25      # plan and release against DTHR/HMD/ZTHR x this (alerts keep the standard volume)
      reversal_penalty: 2.0        # replans: reversing the sense being flown costs this more (= a 60 deg turn)
      min_height_agl_m: 150        # terrain floor: no escape predicted below this height above the ground (NavState.ground_alt_m)
      keep_in_view:                # cost of escapes that take an approaching threat out of the cameras' view
        half_width_deg: 24         # the EO field of regard: +-24.9 deg visible, the IR pair -24..24 deg
        half_height_deg: 17        # visible +-19.45 deg, IR +-9 deg: a margin inside the visible
        cost_per_s: 0.0            # per predicted second out of view; 0 = off (docs/avoidance.md: measured)
  autopilot:                       # own-ship limits the manoeuvre must respect
    min_speed_mps: 25
    max_speed_mps: 80
    max_accel_mps2: 1.0
    max_decel_mps2: 1.0
    max_bank_deg: 30
    max_turn_rate_rad_s: 0.1047    # 6 deg/s
    max_climb_rate_mps: 7.5
    max_descent_rate_mps: 7.5
    max_vertical_accel_mps2: 2.5
topics:
  tracks: dsaa/tracks
  nav: dsaa/nav/state
  gcs_commands: dsaa/gcs/commands
  threats: dsaa/avoid/threats
  command: dsaa/avoid/command
