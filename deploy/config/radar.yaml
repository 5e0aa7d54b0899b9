# radar: TCP client of the radar plot protocol, publishes dsaa/radar/plots.
# Every key is documented in docs/radar.md.
service:
  name: radar
dds:
  qos_file: ../qos/dsaa_qos.xml
topics:
  plots: dsaa/radar/plots
radar:
  host: 127.0.0.1
  port: 47100
  connect_timeout_s: 1.0
  silence_timeout_s: 0.8     # no valid frame (plots or status) this long: DEGRADED "radar link silent" (link kept)
  link_timeout_s: 3.0        # ... and this long: link down, reconnect
  reconnect_initial_s: 0.2   # exponential backoff: 0.2, 0.4, 0.8, ... capped at reconnect_max_s
  reconnect_max_s: 5.0
  reconnect_factor: 2.0
  log_rate_hz: 2             # bad-frame log lines per second on average (each with the counts held back)
  log_burst: 20              # ... and at most this many at once
