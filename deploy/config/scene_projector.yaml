# scene_projector (services/scene_projector/README.md): renders what each camera sees from
# dsaa/sim/truth and serves it as a GigE Vision device at the address, resolution, pixel format
# and rate of that camera's own config. Needs the loopback addresses of
# services/scene_projector/setup_loopback.sh.
service:
  name: scene_projector
log:
  level: info
topics:
  truth: dsaa/sim/truth
projector:
  default_height_agl_m: 1000.0   # scene before the first truth sample
  truth_topic_prefix: dsaa/sim/camera   # per-frame ground truth on <prefix>/<id>/truth
  device_clock: scenario         # frame stamps: the scenario time of the truth each frame shows (wall before the first truth); wall: wall clock at serving
  environment:                   # common/render defaults (docs/renderer.md) unless set here
    seed: 1
    cloud_cover: 0.0                # clear sky in haze, the thesis flight-test condition (docs/renderer.md: clouds)
  cameras:
    - camera_config: camera_pan.yaml
      serial: DSAA-PAN
      packet_loss: 0.0           # probability of dropping each GVSP packet
      sensor: {modality: panchromatic}
    - camera_config: camera_color.yaml
      serial: DSAA-COLOR
      packet_loss: 0.0
      sensor: {modality: color}
    - camera_config: camera_ir_left.yaml
      serial: DSAA-IRL
      packet_loss: 0.0
      sensor: {modality: thermal}
    - camera_config: camera_ir_right.yaml
      serial: DSAA-IRR
      packet_loss: 0.0
      sensor: {modality: thermal}
