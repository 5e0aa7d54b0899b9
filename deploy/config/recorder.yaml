# recorder — every topic of the bus into one SQLite recording (services/recorder/README.md).
service: {name: recorder}
# No shared-memory transport: a killed recorder must not take a peer down (docs/reliability.md).
dds: {domain_id: 0, qos_file: ../qos/dsaa_qos.xml, participant_profile: dsaa_participant}
health: {period_s: 1.0}
recorder:
  path: out/recording.db    # relative to the working directory; env DSAA_RECORDING_PATH overrides
  image_keep_every: 10      # store 1 camera image in N (0: no images); eo/windows are always kept
  exclude: []               # topic keys (below) not to record
  batch_size: 500           # samples per SQLite transaction at most
  flush_period_s: 0.2       # a partial batch is committed after this long [s]
  max_queue_mb: 512         # queue bound; beyond it samples are dropped and counted (drop.<topic>)
topics:
  truth: dsaa/sim/truth
  sim_control: dsaa/sim/control
  sim_status: dsaa/sim/status
  nav_state: dsaa/nav/state
  radar_plots: dsaa/radar/plots
  eo_requests: dsaa/eo/requests
  eo_measurements: dsaa/eo/measurements
  eo_windows: dsaa/eo/windows
  tracks: dsaa/tracks
  threats: dsaa/avoid/threats
  command: dsaa/avoid/command
  gcs_commands: dsaa/gcs/commands
  health: dsaa/health
  pan_image: dsaa/camera/pan/image
  pan_info: dsaa/camera/pan/info
  pan_truth: dsaa/sim/camera/pan/truth
  color_image: dsaa/camera/color/image
  color_info: dsaa/camera/color/info
  color_truth: dsaa/sim/camera/color/truth
  ir_left_image: dsaa/camera/ir_left/image
  ir_left_info: dsaa/camera/ir_left/info
  ir_left_truth: dsaa/sim/camera/ir_left/truth
  ir_right_image: dsaa/camera/ir_right/image
  ir_right_info: dsaa/camera/ir_right/info
  ir_right_truth: dsaa/sim/camera/ir_right/truth
