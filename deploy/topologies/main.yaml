# The main job: the whole system on the default quasi-frontal encounter (grows as services land).
topology:
  name: main
  status_period_s: 2
  services:
    - {name: radar, binary: radar, config: ../config/radar.yaml}
    - {name: radar_sim, binary: radar_sim, config: ../config/radar_sim.yaml}
    - {name: navigation, binary: navigation, config: ../config/navigation.yaml}
    - {name: scenario, binary: scenario, config: ../config/scenario.yaml, ends_run: true, start_after_s: 0.5}
