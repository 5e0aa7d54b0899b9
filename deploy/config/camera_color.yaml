# camera service, color camera (services/camera/README.md). Start: build/bin/camera --config deploy/config/camera_color.yaml
service:
  name: camera.color
log:
  level: info
topics:
  image: dsaa/camera/color/image
  info: dsaa/camera/color/info
camera:
  id: color
  modality: color
  device: 127.0.0.12              # GigE Vision device: dotted address, serial or Aravis id (scene projector: 127.0.0.11-14)
  pixel_format: BayerRG8
  frame_rate_hz: 10
  exposure_s: 0.005
  buffer_count: 4
  packet_resend: false    # the projector's fake camera does not answer resend requests
  packet_timeout_s: 0.02
  frame_retention_s: 0.2
  link_timeout_s: 2.0     # no buffer for this long = device lost
  stale_frame_s: 0.5      # streaming but no complete frame this long (packet loss) = DEGRADED
  reconnect_initial_s: 0.25
  reconnect_max_s: 4.0
  device_clock: scenario       # the scene projector stamps frames in scenario time (flight: synchronized or free_running)
  startup_timeout_s: 5.0
  model:                  # thesis table 3.5, boresight on the nose
    width_px: 1280
    height_px: 960
    fx_px: 1448.752
    fy_px: 1451.470
    cx_px: 644.576
    cy_px: 483.668
    skew: 0.0
    k1: -0.236
    k2: 0.206
    p1: 0.001
    p2: 0.001
    k3: 0.000
    alignment: {yaw_deg: 0.0, pitch_deg: 0.0, roll_deg: 0.0}
