# The IP box in the compose simulation (deploy/compose): the four camera services and
# eo_detection (SCHED_FIFO 20 as in the main topology: the 5 ms exchange with the RTT box);
# the scene projector stands in for the cameras on the box's loopback.
topology:
  name: compose_ip
  status_period_s: 10
  services:
    - {name: eo_detection, binary: eo_detection, config: ../config/eo_detection.yaml, realtime_priority: 20}
    - {name: camera.pan, binary: camera, config: ../config/camera_pan.yaml, max_restarts: 2}
    - {name: camera.color, binary: camera, config: ../config/camera_color.yaml, max_restarts: 2}
    - {name: camera.ir_left, binary: camera, config: ../config/camera_ir_left.yaml, max_restarts: 2}
    - {name: camera.ir_right, binary: camera, config: ../config/camera_ir_right.yaml, max_restarts: 2}
    - {name: scene_projector, binary: scene_projector, config: ../config/scene_projector.yaml, nice: 10}
