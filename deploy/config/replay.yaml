# dsaa-replay — republishes a recording on DDS (services/replay/README.md).
service: {name: replay}
dds: {domain_id: 0, qos_file: ../qos/dsaa_qos.xml}
health: {period_s: 1.0}
replay:
  rate: 1.0                 # time scale over the recorded publish-time spacing (--rate overrides)
  wait_for_readers: 0       # before starting, wait until every writer has this many readers
  match_timeout_s: 10       # ... but at most this long [s]
  start_delay_s: 0.5        # discovery time before the first sample [s]
  ack_timeout_s: 5          # at the end, wait this long for reliable readers to acknowledge [s]
  profiles: {}              # topic name -> data_writer profile, overriding the recorded one
