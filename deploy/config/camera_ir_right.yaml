# camera service, ir_right camera (services/camera/README.md). Start: build/bin/camera --config deploy/config/camera_ir_right.yaml
service:
  name: camera.ir_right
log:
  level: info
topics:
  image: dsaa/camera/ir_right/image
  info: dsaa/camera/ir_right/info
camera:
  id: ir_right
  modality: thermal
  device: 127.0.0.14              # GigE Vision device: dotted address, serial or Aravis id (scene projector: 127.0.0.11-14)
  pixel_format: Mono16
  frame_rate_hz: 30
  exposure_s: 0.01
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
  model:                  # FLIR 320x240, 24 x 18 deg (thesis fig. 3.25), no distortion (3.2.1)
    width_px: 320          # fx = 160 / tan(12 deg), fy = 120 / tan(9 deg), centre (w-1)/2, (h-1)/2
    height_px: 240
    fx_px: 752.741
    fy_px: 757.650
    cx_px: 159.5
    cy_px: 119.5
    alignment: {yaw_deg: 12.0, pitch_deg: 0.0, roll_deg: 0.0}   # eccentric right: the pair abuts at the nose and spans -24 .. 24 deg (visible HFOV 50 deg with its distortion)
