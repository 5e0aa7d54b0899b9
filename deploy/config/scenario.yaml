# scenario — the scenario director (services/scenario/README.md, docs/configuration.md).
service: {name: scenario}
dds: {domain_id: 0, qos_file: ../qos/dsaa_qos.xml}
health: {period_s: 1.0}
log: {level: info}
scenario:
  encounter: quasi_frontal    # a built-in name (quasi_frontal, quasi_frontal_test, chasing, head_on, crossing) or a .yaml/.daa path relative to this file
  rate_hz: 50                 # truth rate [Hz], >= 50
  time_scale: 1.0             # simulated seconds per wall second
  autostart: true             # start without waiting for a SIM_START / GCS start command
  start_delay_s: 3.0          # wall time before starting, so every service has discovered the others
  exit_when_finished: true    # exit (code 0) once the encounter is over: ends the launcher's run
  linger_s: 2.0               # keep publishing the final state this long before exiting
  avoid_mode: from_command    # off | auto | from_command: when the own-ship flies avoidance commands
topics:
  truth: dsaa/sim/truth
  status: dsaa/sim/status
  control: dsaa/sim/control
  gcs_commands: dsaa/gcs/commands
  avoid_command: dsaa/avoid/command
