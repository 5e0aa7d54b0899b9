# The simulation director and the navigation chain only. The navigation path follows the host
# (docs/can.md): with AF_CAN, fcc_sim turns truth into the FCC's NAV frames on can0 and
# can_bridge publishes dsaa/nav/state from them; without, the navigation service does.
topology:
  name: sim_nav
  status_period_s: 2
  services:
    - {name: scenario, binary: scenario, config: ../config/scenario.yaml, ends_run: true}
    - {name: navigation, binary: navigation, config: ../config/navigation.yaml, nav_path: dds}
    - {name: can_bridge, binary: can_bridge, config: ../config/can_bridge.yaml, nav_path: can, realtime_priority: 30}
    - {name: fcc_sim, binary: fcc_sim, config: ../config/fcc_sim.yaml, nav_path: can}
