# The RTT box in the compose simulation: radar, navigation, fusion, avoidance.
topology:
  name: compose_rtt
  status_period_s: 10
  services:
    - {name: radar, binary: radar, config: ../config/compose/radar.yaml}
    - {name: navigation, binary: navigation, config: ../config/navigation.yaml}
    - {name: fusion, binary: fusion, config: ../config/fusion.yaml}
    - {name: avoidance, binary: avoidance, config: ../config/avoidance.yaml}
