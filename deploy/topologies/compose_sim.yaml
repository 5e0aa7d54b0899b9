# The simulation box in the compose simulation (deploy/compose): the scenario director on the
# main job's encounter (thesis 5.3 quasi-frontal flight test). Its exit ends the run.
topology:
  name: compose_sim
  status_period_s: 10
  services:
    - {name: scenario, binary: scenario, config: ../config/scenario.yaml, ends_run: true, start_after_s: 1.0,
       args: [--set, scenario.encounter=quasi_frontal_test]}
