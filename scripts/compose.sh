#!/usr/bin/env bash
# The compose simulation (deploy/compose/docker-compose.yml) in podman containers on this
# machine, from the binaries of build/ (docs/deployment.md, "Containers").
#
#   scripts/compose.sh image   build the image dsaa:latest from build/bin and its libraries
#                              (cached: rebuilt only when a binary, library or config changed)
#   scripts/compose.sh up      image, then start every container (detached)
#   scripts/compose.sh wait    wait (bounded) for the scenario's container to finish the encounter
#   scripts/compose.sh down    stop the containers (the RTT box first: its recorder stops
#                              while its peers are up), remove them and the network
#   scripts/compose.sh test    up, wait, down, dsaa-report on the recording, check the report
#
# Environment: DSAA_BUILD_DIR (build/), DSAA_COMPOSE_OUT (out/compose: logs, recording,
# report), DSAA_COMPOSE_PROJECT (dsaa: container and network names), DSAA_COMPOSE_WAIT_S (300).
# podman reads the project's deploy/compose/containers.conf (CONTAINERS_CONF), never the
# machine's. Exit code 77: podman cannot run containers here (the reason is printed).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DSAA_BUILD_DIR:-$here/build}"
# shellcheck source=lib/binaries.sh
. "$here/scripts/lib/binaries.sh"
out="${DSAA_COMPOSE_OUT:-$here/out/compose}"
project="${DSAA_COMPOSE_PROJECT:-dsaa}"
wait_s="${DSAA_COMPOSE_WAIT_S:-300}"
compose_file="$here/deploy/compose/docker-compose.yml"
export CONTAINERS_CONF="$here/deploy/compose/containers.conf"
export DSAA_COMPOSE_OUT="$out" DSAA_COMPOSE_PROJECT="$project"
say() { echo "compose: $*" >&2; }

# The image holds what the containers run and nothing else: the binaries the compose file and
# its topologies name, every library ldd resolves for them (same paths as on this host, the
# project's own shared libraries included), deploy/ (configs, QoS, topologies, DDS secrets),
# the web monitor's files, busybox (a shell and `ip` for the loopback addresses of the cameras)
# and glibc's name-service modules. The source tree's absolute path is kept (the binaries'
# run paths and defaults point into it) and /dsaa links to it, the compose file's working
# directory as in the Dockerfile's image.
binaries() {
  # the launcher (deploy/compose/start_box.sh), what the compose file starts itself, and what
  # the boxes' topologies (deploy/topologies/compose_*.yaml) start
  { echo dsaa-launch
    grep -oh 'build/bin/[A-Za-z0-9_.-]*' "$compose_file" | sed 's|build/bin/||'
    topology_binaries "$here"/deploy/topologies/compose_*.yaml
  } | sort -u
}

image() {
  command -v podman >/dev/null || { say "podman is not installed (scripts/setup.sh installs it)"; exit 77; }
  local bins=() b
  for b in $(binaries); do
    [ -x "$build/bin/$b" ] || { say "missing $build/bin/$b: build first (scripts/build.sh)"; exit 1; }
    bins+=("$build/bin/$b")
  done
  local files
  files="$( {
    printf '%s\n' "${bins[@]}"
    shared_libraries "${bins[@]}"
    ls /lib/x86_64-linux-gnu/libnss_files.so.2 /lib/x86_64-linux-gnu/libnss_dns.so.2 /bin/busybox
    find "$here/deploy" "$build/share/gcs_web" -type f ! -name ca.key
    echo "$here/services/scene_projector/setup_loopback.sh"
  } | sort -u)"
  # The tag is a digest of every file's content: an unchanged build reuses the image.
  local digest
  digest="$(echo "$files" | xargs sha256sum | sha256sum | cut -c1-16)"
  if podman image exists "localhost/dsaa:$digest"; then
    podman tag "localhost/dsaa:$digest" localhost/dsaa:latest
    say "image dsaa:$digest is current (cached)"
    return
  fi
  local root
  root="$(mktemp -d /tmp/dsaa_image.XXXXXX)"
  echo "$files" | while read -r f; do
    mkdir -p "$root$(dirname "$f")"
    cp -L "$f" "$root$f"
  done
  mkdir -p "$root/bin" "$root/tmp" "$root/etc" "$root/out"
  chmod 1777 "$root/tmp"
  for c in sh ip cat ls ps; do ln -sf busybox "$root/bin/$c"; done
  ln -s "${here#/}" "$root/dsaa"
  printf 'root:x:0:0:root:/root:/bin/sh\n' > "$root/etc/passwd"
  printf 'root:x:0:\n' > "$root/etc/group"
  printf 'hosts: files dns\n' > "$root/etc/nsswitch.conf"
  cp /etc/ld.so.cache "$root/etc/ld.so.cache"
  tar -C "$root" -cf "$root.tar" .
  podman import -q --change WORKDIR=/dsaa --change ENV=DSAA_QOS_FILE=/dsaa/deploy/qos/dsaa_qos.xml \
    "$root.tar" "localhost/dsaa:$digest" >/dev/null
  rm -f "$root.tar"
  podman tag "localhost/dsaa:$digest" localhost/dsaa:latest
  say "built image dsaa:$digest ($(du -sm "$root" | cut -f1) MB, $(echo "$files" | wc -l) files)"
  rm -rf "$root"
  # The images of earlier builds go (400 MB each); one a container still uses stays.
  local old
  for old in $(podman images --format '{{.Repository}}:{{.Tag}}' | grep '^localhost/dsaa:' | grep -v -e ":$digest\$" -e ':latest$'); do
    podman rmi "$old" >/dev/null 2>&1 || true
  done
}

check_podman() {
  # Can podman run a container here at all? (a skip, not a failure, where it cannot)
  local why
  if ! why="$(podman run --rm --network none localhost/dsaa:latest /bin/sh -c 'exit 0' 2>&1)"; then
    say "podman cannot run containers on this machine: $why"
    exit 77
  fi
}

pc() { podman-compose -p "$project" -f "$compose_file" "$@"; }

grant_rt() {
  # On a cgroup-v1 host with real-time group scheduling a container has no real-time budget
  # (podman-compose 1.0.3 has no cpu_rt_runtime): give each container the compose file's
  # x-rt-runtime-us from the host (podman's parent cgroup first: it must hold the sum of its children's). The
  # containers' start_box.sh waits for it. Nothing to do elsewhere (cgroup v2, no RT groups).
  local base=/sys/fs/cgroup/cpu svc val cg total=0
  [ -f "$base/cpu.rt_runtime_us" ] || return 0
  local wanted
  wanted="$(/usr/bin/python3 -c 'import sys, yaml
for n, s in yaml.safe_load(open(sys.argv[1]))["services"].items():
    if s.get("x-rt-runtime-us"): print(n, int(s["x-rt-runtime-us"]))' "$compose_file")"
  while read -r svc val; do total=$((total + val)); done <<<"$wanted"
  while read -r svc val; do
    [ -n "$svc" ] || continue
    cg="$base$(podman inspect -f '{{.State.CgroupPath}}' "${project}_$svc")"
    [ -f "$cg/cpu.rt_runtime_us" ] || { say "no cgroup $cg for ${project}_$svc: it runs without real-time budget"; continue; }
    [ "$(cat "$(dirname "$cg")/cpu.rt_runtime_us")" -ge "$total" ] || echo "$total" >"$(dirname "$cg")/cpu.rt_runtime_us"
    echo "$val" >"$cg/cpu.rt_runtime_us"
  done <<<"$wanted"
}

up() {
  image
  check_podman
  down >/dev/null 2>&1 || true
  rm -rf "$out"
  mkdir -p "$out"
  pc up -d >"$out/compose_up.log" 2>&1 || { cat "$out/compose_up.log" >&2; say "podman-compose up failed"; exit 1; }
  grant_rt
  say "up: $(podman ps --filter "label=io.podman.compose.project=$project" --format '{{.Names}}' | tr '\n' ' ')"
}

wait_run() {
  # The scenario's container ends the run: the director exits when the encounter is over.
  local rc
  if ! rc="$(timeout "$wait_s" podman wait "${project}_sim")"; then
    say "the encounter did not end within ${wait_s} s"
    return 1
  fi
  say "the scenario finished (exit $rc)"
  [ "$rc" = 0 ]
}

down() {
  # The RTT box first: its launcher stops the recorder before its peers (stop_first), then the
  # rest; 60 s covers the launcher's 20 s grace per wave.
  local c
  for c in rtt ip gcs sim; do
    podman stop -t 60 "${project}_$c" >/dev/null 2>&1 || true
  done
  : >"$out/exit_codes.txt"
  for c in rtt ip gcs sim; do
    podman logs "${project}_$c" >"$out/$c.console.log" 2>&1 || true
    echo "$c $(podman inspect -f '{{.State.ExitCode}}' "${project}_$c" 2>/dev/null || echo none)" >>"$out/exit_codes.txt"
  done
  pc down >/dev/null 2>&1 || true
  podman network rm -f "${project}_dsaa" >/dev/null 2>&1 || true
}

case "${1:-}" in
  image) image ;;
  up) up ;;
  wait) wait_run ;;
  down) mkdir -p "$out"; down ;;
  test) exec /usr/bin/python3 "$here/tests/compose/check_compose.py" --script "$0" --build "$build" --out "$out" ;;
  *) echo "usage: scripts/compose.sh image|up|wait|down|test" >&2; exit 2 ;;
esac
