# The simulated system as containers: the IP role (cameras, eo_detection) and the RTT role
# (radar, fusion, navigation, avoidance) in separate containers on one bridge network, the
# simulation (scenario, radar_sim, scene_projector) and the ground station in theirs.
# Every container runs the UDP-only participant profile (env DSAA_PARTICIPANT_PROFILE) on its
# bridge interface eth0 (env DSAA_DDS_INTERFACES: the profile sends only where it is told), the
# same profile tests/netns exercises with network namespaces on a machine without a Docker
# engine. Only the radar link (host radar_sim) and the gateway's addresses differ from the
# one-machine configs: deploy/config/compose/.
#
#   docker compose -f deploy/compose/docker-compose.yml up --build
x-dsaa: &dsaa
  build: {context: ../.., dockerfile: deploy/compose/Dockerfile}
  image: dsaa:latest
  environment:
    DSAA_DOMAIN_ID: "0"
    DSAA_PARTICIPANT_PROFILE: dsaa_participant_udp
    DSAA_DDS_INTERFACES: eth0
  networks: [dsaa]
  shm_size: "512m"

services:
  scenario:
    <<: *dsaa
    command: [build/bin/scenario, --config, deploy/config/scenario.yaml]
  radar_sim:
    <<: *dsaa
    command: [build/bin/radar_sim, --config, deploy/config/compose/radar_sim.yaml]
  scene_projector:
    <<: *dsaa
    command: [build/bin/scene_projector, --config, deploy/config/scene_projector.yaml]
    network_mode: "service:ip"   # GigE Vision on the IP box's loopback, as on the bench
  ip:
    <<: *dsaa
    # The IP box: the four camera services and eo_detection in one container.
    command: [build/bin/dsaa-launch, --topology, deploy/topologies/compose_ip.yaml, --out, /tmp/ip]
  rtt:
    <<: *dsaa
    # The RTT box: radar, navigation, fusion, avoidance.
    command: [build/bin/dsaa-launch, --topology, deploy/topologies/compose_rtt.yaml, --out, /tmp/rtt]
  gcs_gateway:
    <<: *dsaa
    command: [build/bin/gcs_gateway, --config, deploy/config/compose/gcs_gateway.yaml]
    ports: ["8080:8080", "14550:14550/udp"]

networks:
  dsaa:
    driver: bridge
