# DDS Security: who may publish and subscribe what (docs/security.md). The one place for the
# rule: scripts/dds_secrets.py makes each identity's signed permissions document from this
# table, and the DDS access-control plugin enforces it on every participant (a writer or reader
# not granted here cannot be created, and a remote one claiming it is not matched).
# Topic names are the defaults of docs/topics.md; "*" matches within and across "/" (fnmatch,
# as DDS Security does). Every identity publishes its own heartbeat (dsaa/health: runtime).
# An identity is the certificate subject "CN=dsaa.<identity>"; a service uses its own name
# unless dds.identity says otherwise (the four cameras share "camera").
validity_years: 5            # of the certificates and the permission grants
domains: [0, 232]            # domain ids covered by the governance and every grant
identities:
  scenario:
    publish: [dsaa/sim/truth, dsaa/sim/status]
    subscribe: [dsaa/sim/control, dsaa/gcs/commands, dsaa/avoid/command]
  navigation:
    publish: [dsaa/nav/state]
    subscribe: [dsaa/sim/truth]
  # The FCC over CAN (docs/can.md): the bridge publishes navigation in the navigation service's
  # place and sends tracks, threats and the command to the FCC; fcc_sim is the FCC's simulator.
  can_bridge:
    publish: [dsaa/nav/state]
    subscribe: [dsaa/tracks, dsaa/avoid/threats, dsaa/avoid/command]
  fcc_sim:
    publish: []
    subscribe: [dsaa/sim/truth]
  radar_sim:
    publish: []
    subscribe: [dsaa/sim/truth]
  radar:
    publish: [dsaa/radar/plots]
    subscribe: []
  camera:
    publish: [dsaa/camera/*/image, dsaa/camera/*/info]
    subscribe: []
  scene_projector:
    publish: [dsaa/sim/camera/*/truth]
    subscribe: [dsaa/sim/truth]
  eo_detection:
    publish: [dsaa/eo/measurements, dsaa/eo/windows]
    subscribe: [dsaa/eo/requests, dsaa/nav/state, dsaa/camera/*/image, dsaa/camera/*/info]
  fusion:
    publish: [dsaa/tracks, dsaa/eo/requests]
    subscribe: [dsaa/nav/state, dsaa/radar/plots, dsaa/eo/measurements]
  avoidance:
    publish: [dsaa/avoid/threats, dsaa/avoid/command]
    subscribe: [dsaa/tracks, dsaa/nav/state, dsaa/gcs/commands]
  gcs_gateway:
    publish: [dsaa/gcs/commands]
    subscribe: [dsaa/nav/state, dsaa/tracks, dsaa/avoid/threats, dsaa/avoid/command, dsaa/health,
                dsaa/eo/measurements, dsaa/eo/windows, dsaa/sim/status, dsaa/camera/*/info]
  recorder:
    publish: []
    subscribe: ["dsaa/*"]
  # Replays a recording's sensor streams for offline runs; never the commands (those come from
  # the avoidance and the gateway that run against the replay).
  replay:
    publish: [dsaa/sim/truth, dsaa/sim/status, dsaa/nav/state, dsaa/radar/plots, dsaa/camera/*,
              dsaa/sim/camera/*/truth, dsaa/eo/requests, dsaa/eo/measurements, dsaa/eo/windows,
              dsaa/tracks, dsaa/avoid/threats]
    subscribe: []
  launcher:
    publish: []
    subscribe: [dsaa/health, dsaa/sim/status, dsaa/tracks, dsaa/eo/requests, dsaa/eo/measurements,
                dsaa/avoid/threats, dsaa/avoid/command]
  # Operators' tools: watch everything, start/stop/pause the simulation.
  operator:
    publish: [dsaa/sim/control]
    subscribe: ["dsaa/*"]
  # The test suite's probes stand in for any service (they inject and observe every topic).
  # Made with the others so the suite runs secured; a flight installation leaves it out
  # (scripts/dds_secrets.py --without harness).
  harness:
    publish: ["*"]
    subscribe: ["*"]
