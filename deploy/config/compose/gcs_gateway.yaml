# Compose variant of deploy/config/gcs_gateway.yaml; set gcs_address to the ground station.
# gcs_gateway — MAVLink v2 ground link and web monitor (services/gcs_gateway/README.md, docs/gcs.md).
service:
  name: gcs_gateway
log:
  level: info
gcs_gateway:
  system_id: 1                # MAVLink system id of the aircraft on the ground link
  component_id: 1             # MAV_COMP_ID_AUTOPILOT1, so a stock GCS shows the vehicle
  mav_type: FIXED_WING        # FIXED_WING | GENERIC | ONBOARD_CONTROLLER
  tick_hz: 50                 # main loop: uplink polling and telemetry scheduling
  stale_after_s: 2.0          # samples older than this are not sent
  # home_alt_m: 300           # reference of GLOBAL_POSITION_INT.relative_alt (default: first fix)
  link:
    bind_address: 0.0.0.0
    bind_port: 14551
    gcs_address: 127.0.0.1    # telemetry goes here; commands are accepted only from this address
    gcs_port: 14550
    signing_passphrase_file: ""   # file holding the passphrase (key = SHA-256 of it); "" = unsigned link
    require_signing: false        # the compose simulation's GCS link is unsigned (its own network only)
    link_id: 0
  commands:                   # MAV_CMD ids (MAV_CMD_USER_1..4)
    start_test: 31010
    terminate_test: 31011
    set_avoid_mode: 31012     # param1: 0 OFF, 1 ADVISORY, 2 AUTO
    pause_test: 31013
  rates_hz:
    heartbeat: 1
    attitude: 10
    global_position_int: 5
    adsb_vehicle: 2           # per firm track
    collision: 2              # per threat with an alert
    sys_status: 1
    statustext_max: 5
  sys_status_sensors:         # service -> MAV_SYS_STATUS_SENSOR bits it stands for
    navigation: [AHRS, GPS]
    radar: [PROXIMITY]
    fusion: [PROXIMITY]
    eo_detection: [VISION_POSITION]
    camera: [VISION_POSITION]
    avoidance: [OBSTACLE_AVOIDANCE]
  web:
    enabled: true
    address: 0.0.0.0          # the container publishes the port; the host decides who reaches it
    port: 8080
    rate_hz: 5
    max_eo_answers: 40
    max_windows: 4
    range_rings_m: [1000, 2000, 5000, 10000]
  cameras: []                 # the frames stay on the IP box (docs/deployment.md, "Containers")
topics:
  nav_state: dsaa/nav/state
  tracks: dsaa/tracks
  threats: dsaa/avoid/threats
  avoid_command: dsaa/avoid/command
  health: dsaa/health
  eo_measurements: dsaa/eo/measurements
  eo_windows: dsaa/eo/windows
  sim_status: dsaa/sim/status
  camera_prefix: dsaa/camera
  gcs_commands: dsaa/gcs/commands
