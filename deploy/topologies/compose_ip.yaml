# The IP box in the compose simulation: the four camera services and eo_detection.
topology:
  name: compose_ip
  status_period_s: 10
  services:
    - {name: eo_detection, binary: eo_detection, config: ../config/eo_detection.yaml}
    - {name: camera.pan, binary: camera, config: ../config/camera_pan.yaml}
    - {name: camera.color, binary: camera, config: ../config/camera_color.yaml}
    - {name: camera.ir_left, binary: camera, config: ../config/camera_ir_left.yaml}
    - {name: camera.ir_right, binary: camera, config: ../config/camera_ir_right.yaml}
