# The simulated system as containers, one per box (docs/deployment.md, "Containers"):
#   sim  the scenario director (the simulated world: truth on the bus)
#   ip   the IP box: the four camera services and eo_detection, with the scene projector
#        standing in for the cameras on the box's own loopback (GigE Vision, as on the bench)
#   rtt  the RTT box: radar, navigation, fusion, avoidance and the recorder, with radar_sim
#        standing in for the radar on the box's loopback (the radar's own link)
#   gcs  the ground station gateway (MAVLink link, web monitor)
# Each container is its own network host on one internal bridge network (no route beyond it)
# and runs the UDP-only participant profile (env DSAA_PARTICIPANT_PROFILE) on its bridge
# interface eth0 (env DSAA_DDS_INTERFACES): DDS between the boxes goes over the bridge only.
#
#   scripts/compose.sh up|wait|down|test     podman, image from build/ (this machine, CI)
#   docker compose -f deploy/compose/docker-compose.yml up --build   (a Docker host: the
#       Dockerfile builds the same layout from source)
x-dsaa: &dsaa
  build: {context: ../.., dockerfile: deploy/compose/Dockerfile}
  image: dsaa:latest
  environment:
    DSAA_DOMAIN_ID: "0"
    DSAA_PARTICIPANT_PROFILE: dsaa_participant_udp
    DSAA_DDS_INTERFACES: eth0
    DSAA_QOS_FILE: /dsaa/deploy/qos/dsaa_qos.xml
  networks: [dsaa]
  shm_size: "512m"
  # logs, health summaries and the recording (scripts/compose.sh: DSAA_COMPOSE_OUT)
  volumes: ["${DSAA_COMPOSE_OUT:-../../out/compose}:/out"]

services:
  ip:
    <<: *dsaa
    container_name: ${DSAA_COMPOSE_PROJECT:-dsaa}_ip
    # NET_ADMIN in its own network namespace only: the cameras' loopback addresses
    cap_add: [NET_ADMIN, SYS_NICE]
    # eo_detection SCHED_FIFO as on the bench (the 5 ms IP <-> RTT exchange): on a cgroup-v1
    # host with real-time group scheduling a budget of 300 ms per second (compose.sh grants it;
    # with Docker on such a host use cpu_rt_runtime), and 8x a process's CPU weight
    x-rt-runtime-us: 300000
    cpu_shares: 8192
    command: [/bin/sh, deploy/compose/start_box.sh, ip]
  rtt:
    <<: *dsaa
    container_name: ${DSAA_COMPOSE_PROJECT:-dsaa}_rtt
    # fusion and the recorder SCHED_FIFO as on the bench
    cap_add: [SYS_NICE]
    x-rt-runtime-us: 300000
    cpu_shares: 8192
    command: [/bin/sh, deploy/compose/start_box.sh, rtt]
  gcs:
    <<: *dsaa
    container_name: ${DSAA_COMPOSE_PROJECT:-dsaa}_gcs
    command: [build/bin/gcs_gateway, --config, deploy/config/compose/gcs_gateway.yaml]
  sim:
    <<: *dsaa
    container_name: ${DSAA_COMPOSE_PROJECT:-dsaa}_sim
    # started last; its exit (the encounter over) ends the run
    depends_on: [ip, rtt, gcs]
    command: [/bin/sh, deploy/compose/start_box.sh, sim]

networks:
  dsaa:
    driver: bridge
    internal: true
