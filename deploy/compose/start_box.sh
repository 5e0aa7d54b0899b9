#!/bin/sh
# A box of the compose simulation: start_box.sh BOX  (sim, ip, rtt: deploy/topologies/compose_BOX.yaml
# under dsaa-launch, logs and health summary in /out/BOX). Run from /dsaa in the container.
# - The IP box's scene projector serves the cameras on 127.0.0.11-14: they are added to lo
#   (NET_ADMIN, the container's own network namespace).
# - On a cgroup-v1 host with real-time group scheduling a container starts with no real-time
#   budget, so the topology's SCHED_FIFO services would run normally: wait (at most 20 s) for
#   the budget (x-rt-runtime-us in the compose file; scripts/compose.sh grants it under podman)
#   when the topology asks for real-time priorities.
set -e
box="$1"
topology="deploy/topologies/compose_$box.yaml"
rt=/sys/fs/cgroup/cpu/cpu.rt_runtime_us
if [ -f "$rt" ] && grep -q realtime_priority "$topology"; then
  n=0
  while [ "$(cat "$rt")" -le 0 ] && [ "$n" -lt 100 ]; do sleep 0.2; n=$((n + 1)); done
  echo "start_box: real-time budget $(cat "$rt") us per $(cat /sys/fs/cgroup/cpu/cpu.rt_period_us) us"
fi
if [ "$box" = ip ]; then services/scene_projector/setup_loopback.sh 11 4 >/dev/null; fi
exec build/bin/dsaa-launch --bin build/bin --topology "$topology" --out "/out/$box"
