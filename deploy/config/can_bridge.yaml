# can_bridge — the RTT's CAN link to the flight control computer (services/can_bridge/README.md, docs/can.md).
service: {name: can_bridge}
dds: {domain_id: 0, qos_file: ../qos/dsaa_qos.xml}
health: {period_s: 1.0}
can_bridge:
  interface: can0           # SocketCAN interface (vcan0 in the VM test)
  reconnect_s: 0.2          # reopen attempts while the link is down (bus-off, interface down)
  error_frames: true        # receive CAN error frames (counted, bus-off closes and reopens)
  filters:                  # kernel receive filters: the FCC's identifiers 0x100-0x1FF
    - {id: 0x100, mask: 0x700}
  ned_origin: {lat_deg: 41.03, lon_deg: 13.94, alt_m: 0}   # origin of position_ned_m (the scenario's)
  nav_stale_after_s: 0.2    # no complete solution this long -> DEGRADED, DAA_STATUS.NavOk 0
  log_first_rejects: 20     # log each of the first N rejected frames of a reason, then every 100th
topics:
  state: dsaa/nav/state
  tracks: dsaa/tracks
  threats: dsaa/avoid/threats
  command: dsaa/avoid/command
