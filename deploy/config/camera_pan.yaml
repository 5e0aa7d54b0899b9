# camera service, pan camera (services/camera/README.md). Start: build/bin/camera --config deploy/config/camera_pan.yaml
service:
  name: camera.pan
log:
  level: info
topics:
  image: dsaa/camera/pan/image
  info: dsaa/camera/pan/info
camera:
  id: pan
  modality: panchromatic
  device: 127.0.0.11              # GigE Vision device: dotted address, serial or Aravis id (scene projector: 127.0.0.11-14)
  pixel_format: Mono8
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
  model:                  # thesis table 3.4 (Bouguet toolbox calibration), boresight on the nose
    width_px: 1280
    height_px: 960
    fx_px: 1434.115
    fy_px: 1436.389
    cx_px: 643.563
    cy_px: 473.611
    skew: 0.0
    k1: -0.240
    k2: 0.201
    p1: 0.001
    p2: 0.002
    k3: 0.000
    alignment: {yaw_deg: 0.0, pitch_deg: 0.0, roll_deg: 0.0}
