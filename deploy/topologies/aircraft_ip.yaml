# The aircraft's IP box (thesis 2.2.2: the image-processing CPU): the four camera services
# and eo_detection, on the real GigE Vision cameras. Installed as systemd units
# (dsaa-ip.target; scripts/install_aircraft.sh, docs/deployment.md "The aircraft"); on the
# bench dsaa-launch runs it the same way. eo_detection answers the RTT box's requests within
# 5 ms (thesis table 2.3): SCHED_FIFO on a core of its own, the cameras on the other.
topology:
  name: aircraft_ip
  status_period_s: 10
  services:
    - {name: eo_detection, binary: eo_detection, config: ../config/eo_detection.yaml, realtime_priority: 20, cpus: [1], max_restarts: 5}
    - {name: camera.pan, binary: camera, config: ../config/camera_pan.yaml, cpus: [0], max_restarts: 5}
    - {name: camera.color, binary: camera, config: ../config/camera_color.yaml, cpus: [0], max_restarts: 5}
    - {name: camera.ir_left, binary: camera, config: ../config/camera_ir_left.yaml, cpus: [0], max_restarts: 5}
    - {name: camera.ir_right, binary: camera, config: ../config/camera_ir_right.yaml, cpus: [0], max_restarts: 5}
