# The aircraft's RTT box (thesis 2.2.2: radar, tracking, CAN to the flight control computer):
# the radar, navigation from the FCC over CAN (can_bridge), fusion, avoidance, the ground link
# and the recorder. Installed as systemd units (dsaa-rtt.target; scripts/install_aircraft.sh,
# docs/deployment.md "The aircraft"). The CAN link and fusion run SCHED_FIFO on a core of their
# own (the 5 ms IP <-> RTT exchange, the FCC's 50 Hz frames); the recorder FIFO 10 below them,
# stopped first (systemd orders it after every other unit of the box).
topology:
  name: aircraft_rtt
  status_period_s: 10
  services:
    - {name: recorder, binary: recorder, config: ../config/recorder.yaml, realtime_priority: 10, cpus: [0], stop_first: true,
       max_restarts: 5, args: [--set, recorder.path=/var/lib/dsaa/recording.db]}
    - {name: can_bridge, binary: can_bridge, config: ../config/can_bridge.yaml, realtime_priority: 30, cpus: [1], max_restarts: 5}
    - {name: radar, binary: radar, config: ../config/radar.yaml, cpus: [0], max_restarts: 5}
    - {name: fusion, binary: fusion, config: ../config/fusion.yaml, realtime_priority: 20, cpus: [1], max_restarts: 5}
    - {name: avoidance, binary: avoidance, config: ../config/avoidance.yaml, cpus: [0], max_restarts: 5}
    - {name: gcs_gateway, binary: gcs_gateway, config: ../config/gcs_gateway.yaml, cpus: [0], max_restarts: 5,
       args: [--set, gcs_gateway.web.root=/opt/dsaa/share/gcs_web]}
