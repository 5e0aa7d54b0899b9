# The simulation director and the navigation chain only.
topology:
  name: sim_nav
  status_period_s: 2
  services:
    - {name: scenario, binary: scenario, config: ../config/scenario.yaml, ends_run: true}
    - {name: navigation, binary: navigation, config: ../config/navigation.yaml}
