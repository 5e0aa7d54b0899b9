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
    bind_address: 127.0.0.1
    bind_port: 14551
    gcs_address: 127.0.0.1    # telemetry goes here; commands are accepted only from this address
    gcs_port: 14550
    signing_passphrase_file: ../secrets/mavlink_passphrase  # the passphrase (key = SHA-256 of it); scripts/setup.sh makes a random one
    require_signing: true           # false (and an empty file name) for an unsigned link
    link_id: 0
    receive_buffer_bytes: 4194304   # uplink socket receive buffer asked of the kernel (SO_RCVBUFFORCE as root)
    max_datagrams_per_tick: 4096    # uplink datagrams handled per tick at most (the socket is drained each tick)
    max_commands_per_s: 5           # accepted commands per second on average; beyond: TEMPORARILY_REJECTED, counted
    command_burst: 5                # ... and at once
    allowed_sysids: [255]           # GCS system ids commands are taken from (QGroundControl: 255); [] = any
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
    address: 127.0.0.1        # loopback by default: open it to the ground LAN deliberately
    port: 8080
    allowed_origins: []       # http[s]://host[:port] of other pages that may open /ws (default: same origin only)
    rate_hz: 5
    max_eo_answers: 40
    max_windows: 4
    range_rings_m: [1000, 2000, 5000, 10000]
  cameras: [pan, color, ir_left, ir_right]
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
