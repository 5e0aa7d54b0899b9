# The RTT box in the compose simulation (deploy/compose): radar, navigation, fusion, avoidance
# (advisory, as in the main job) and the recorder (the recording in the container's /out);
# radar_sim stands in for the radar on the box's loopback. The recorder stops first. The
# camera images stay on the IP box (as on the aircraft: the link carries the 5 ms EO exchange,
# not frames): the RTT box's recorder leaves them out; every other topic is recorded.
topology:
  name: compose_rtt
  status_period_s: 10
  services:
    - {name: recorder, binary: recorder, config: ../config/recorder.yaml, stop_first: true, realtime_priority: 10,
       args: [--set, recorder.path=/out/recording.db, --set, "recorder.exclude=[pan_image, color_image, ir_left_image, ir_right_image]"]}
    - {name: radar, binary: radar, config: ../config/radar.yaml}
    - {name: navigation, binary: navigation, config: ../config/navigation.yaml}
    - {name: fusion, binary: fusion, config: ../config/fusion.yaml, realtime_priority: 20}
    - {name: avoidance, binary: avoidance, config: ../config/avoidance.yaml, args: [--set, avoidance.mode=advisory]}
    - {name: radar_sim, binary: radar_sim, config: ../config/radar_sim.yaml}
