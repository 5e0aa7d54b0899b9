# The main job: the whole system on the thesis's quasi-frontal flight test (5.3), every service
# its own process. As in those flights, the autonomous avoidance is not engaged: it runs
# ADVISORY (threats, alerts and the escape it would command go to the GCS and the recording),
# so the EO chain sees the whole frontal approach. `--set` overrides one config key.
# Start order: consumers first (recorder, ground station, RTT, IP), then the simulation, the
# scenario director last (its exit ends the run).
topology:
  name: main
  status_period_s: 5
  dds_security: false  # DSAA_DDS_SECURITY=on runs it secured (docs/security.md: its latency cost, why not by default)
  services:
    # The IP <-> RTT pair runs SCHED_FIFO (as root; otherwise normally): the 5 ms exchange of thesis
    # table 2.3 must not wait behind the renderer. The recorder runs FIFO 10, below them: it
    # stamps the bus for the report (and loses nothing), using ~7 % of a core.
    # The recorder stops first, while its peers are still up (stop_first: docs/reliability.md).
    - {name: recorder, binary: recorder, config: ../config/recorder.yaml, realtime_priority: 10, stop_first: true}
    - {name: gcs_gateway, binary: gcs_gateway, config: ../config/gcs_gateway.yaml}
    - {name: radar, binary: radar, config: ../config/radar.yaml}
    - {name: navigation, binary: navigation, config: ../config/navigation.yaml}
    - {name: fusion, binary: fusion, config: ../config/fusion.yaml, realtime_priority: 20}
    - {name: avoidance, binary: avoidance, config: ../config/avoidance.yaml, args: [--set, avoidance.mode=advisory]}
    - {name: eo_detection, binary: eo_detection, config: ../config/eo_detection.yaml, realtime_priority: 20}
    - {name: camera.pan, binary: camera, config: ../config/camera_pan.yaml, max_restarts: 2}
    - {name: camera.color, binary: camera, config: ../config/camera_color.yaml, max_restarts: 2}
    - {name: camera.ir_left, binary: camera, config: ../config/camera_ir_left.yaml, max_restarts: 2}
    - {name: camera.ir_right, binary: camera, config: ../config/camera_ir_right.yaml, max_restarts: 2}
    # Cameras restart on a crash (max_restarts): once in the session-3 runs Aravis's client
    # aborted allocating 34 GB when it connected while the projector was still bringing up
    # its other devices; a restarted camera service reconnects in ~2 s.
    # The renderer is the HIL stand-in for the sky, not flight code: it yields the CPU to RTT/IP.
    - {name: scene_projector, binary: scene_projector, config: ../config/scene_projector.yaml, nice: 10}
    - {name: radar_sim, binary: radar_sim, config: ../config/radar_sim.yaml}
    - {name: scenario, binary: scenario, config: ../config/scenario.yaml, ends_run: true, start_after_s: 1.0,
       args: [--set, scenario.encounter=quasi_frontal_test]}
