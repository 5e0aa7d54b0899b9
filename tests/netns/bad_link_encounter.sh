#!/usr/bin/env bash
# The main job's encounter split over two network namespaces, the IP box (compose_ip.yaml:
# cameras, eo_detection, the scene projector) and the RTT box (compose_rtt.yaml and
# compose_sim.yaml: radar, navigation, fusion, avoidance, the recorder, radar_sim, the
# scenario), joined by an Ethernet link: once clean (no delay, no loss), once 2 ms delay and 1 %
# loss each way. The link (--link):
#   vm-netem   tests/netns/netem_vm.sh: a qemu VM bridging the two namespaces' TAP devices with
#              the kernel's `tc qdisc add dev ethX root netem delay 2ms loss 1%` on each egress
#              (this host's kernel has no netem)
#   emulator   tests/netns/link_emulator.py: a user-space relay that delays and drops frames
#   auto       vm-netem where qemu and Debian's kernel can run, else the emulator (default)
# Before the services start, tests/netns/udp_probe.py checks that the link carries traffic and
# measures its own round trip (link_probe.txt). Prints per run the EO requests and answers, the
# IP <-> RTT hops from dsaa-report and the link's counters (docs/deployment.md, "Two boxes
# under a bad network"), and checks (ctest test_netns_bad_link, --link vm-netem): every EO
# request answered and no service dead in both runs; the clean link's hops p99 < 5 ms; on the
# bad link the request hop's median at least the 2 ms delay and under 5 ms, frames dropped by it
# (netem's own counters with the VM).
#   tests/netns/bad_link_encounter.sh [--link vm-netem|emulator|auto] [OUT]
#   (root; OUT default /tmp/dsaa_bad_link; exit 77 not root, or --link vm-netem and no VM here)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${DSAA_BUILD_DIR:-$here/build}"
link=auto
if [ "${1:-}" = --link ]; then link="${2:-}"; shift 2; fi
case "$link" in vm-netem|emulator|auto) ;; *) echo "bad_link_encounter: --link must be vm-netem, emulator or auto (got '$link')" >&2; exit 2 ;; esac
out="${1:-/tmp/dsaa_bad_link}"
[ "$(id -u)" = 0 ] || { echo "bad_link_encounter: needs root (ip netns)" >&2; exit 77; }
ipns="dsaa_blip_$$" rttns="dsaa_blrtt_$$"
ip_addr=10.215.1.1 rtt_addr=10.215.1.2
# Whatever ends the script (a failed step under set -e included) takes the run's processes and
# namespaces with it: nothing is left to load the machine for the tests after this one.
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  ip netns del "$ipns" 2>/dev/null || true
  ip netns del "$rttns" 2>/dev/null || true
}
trap cleanup EXIT
rt=(chrt -f 40)   # the probe's ends, so that it measures the link and not the scheduler
"${rt[@]}" true 2>/dev/null || rt=()

link_end() {  # link_end DEV NS ADDR/PREFIX: the TAP device made by the link, as the box's NIC
  ip link set "$1" netns "$2"
  ip netns exec "$2" sysctl -q -w "net.ipv6.conf.$1.disable_ipv6=1"
  ip -n "$2" addr add "$3" dev "$1"
  ip -n "$2" link set "$1" up multicast on
  ip -n "$2" route add 224.0.0.0/4 dev "$1"
}

# link_start KIND DIR DELAY_MS LOSS_PCT: the link's program (its pid in link_pid), waited for until
# it has made dsaa_la and dsaa_lb. Returns 77 when the VM cannot run here, 1 when it failed.
link_start() {
  local kind="$1" dir="$2" rc=0
  if [ "$kind" = vm-netem ]; then
    "$here/tests/netns/netem_vm.sh" "$here" --delay-ms "$3" --loss-pct "$4" --stats "$dir/link_stats.txt" \
      --console "$dir/vm_console.log" >"$dir/link.log" 2>&1 &
  else
    /usr/bin/python3 "$here/tests/netns/link_emulator.py" --delay-ms "$3" --loss-pct "$4" --stats "$dir/link_stats.txt" \
      >"$dir/link.log" 2>&1 &
  fi
  link_pid=$!; pids+=("$link_pid")
  # The VM boots in ~5 s under TCG on an idle machine; netem_vm.sh itself gives up after 120 s.
  for _ in $(seq 1500); do
    grep -q "^ready" "$dir/link.log" && return 0
    kill -0 "$link_pid" 2>/dev/null || { wait "$link_pid" || rc=$?; [ "$rc" = 77 ] && return 77; return 1; }
    sleep 0.1
  done
  return 1
}

run() {  # run NAME DELAY_MS LOSS_PCT
  local name="$1" dir="$out/$1" ipl rttl siml rc=0 lrc=0 kind="$link" echo_pid t0=$SECONDS t1 t2 t3
  rm -rf "$dir"; mkdir -p "$dir"
  ip netns add "$ipns"; ip netns add "$rttns"
  ip -n "$ipns" link set lo up; ip -n "$rttns" link set lo up
  ip netns exec "$ipns" sh "$here/services/scene_projector/setup_loopback.sh" 11 4 >/dev/null
  [ "$kind" = auto ] && kind=vm-netem
  link_start "$kind" "$dir" "$2" "$3" || lrc=$?
  if [ "$lrc" = 77 ] && [ "$link" = auto ]; then
    echo "bad_link_encounter: $name: $(cat "$dir/link.log"); the user-space emulator instead" >&2
    kind=emulator link=emulator lrc=0   # (for the next run too)
    link_start "$kind" "$dir" "$2" "$3" || lrc=$?
  fi
  if [ "$lrc" = 77 ]; then echo "bad_link_encounter: SKIPPED: $(cat "$dir/link.log")"; exit 77; fi
  [ "$lrc" = 0 ] || { echo "bad_link_encounter: $name: the $kind link did not come up ($dir/link.log: $(tail -3 "$dir/link.log"))" >&2; return 1; }
  echo "link $kind" > "$dir/link_kind.txt"
  link_end dsaa_la "$ipns" "$ip_addr/24"
  link_end dsaa_lb "$rttns" "$rtt_addr/24"
  ip netns exec "$rttns" "${rt[@]}" /usr/bin/python3 "$here/tests/netns/udp_probe.py" echo "$rtt_addr" 47999 &
  echo_pid=$!; pids+=("$echo_pid")
  ip netns exec "$ipns" "${rt[@]}" /usr/bin/python3 "$here/tests/netns/udp_probe.py" ping "$rtt_addr" 47999 \
    --count 300 --interval-ms 10 --wait-s 30 >"$dir/link_probe.txt" ||
    { echo "bad_link_encounter: $name: the $kind link carries no traffic" >&2; return 1; }
  kill -TERM "$echo_pid"; wait "$echo_pid" 2>/dev/null || true
  t1=$SECONDS
  local env=(env DSAA_PARTICIPANT_PROFILE=dsaa_participant_udp DSAA_RECORDING_PATH="$dir/recording.db")
  ip netns exec "$ipns" "${env[@]}" DSAA_DDS_INTERFACES=dsaa_la "$build/bin/dsaa-launch" \
    --topology "$here/deploy/topologies/compose_ip.yaml" --out "$dir/ip" >"$dir/ip.console.log" 2>&1 &
  ipl=$!; pids+=("$ipl")
  ip netns exec "$rttns" "${env[@]}" DSAA_DDS_INTERFACES=dsaa_lb "$build/bin/dsaa-launch" \
    --topology "$here/deploy/topologies/compose_rtt.yaml" --out "$dir/rtt" >"$dir/rtt.console.log" 2>&1 &
  rttl=$!; pids+=("$rttl")
  ip netns exec "$rttns" "${env[@]}" DSAA_DDS_INTERFACES=dsaa_lb "$build/bin/dsaa-launch" \
    --topology "$here/deploy/topologies/compose_sim.yaml" --out "$dir/sim" >"$dir/sim.console.log" 2>&1 &
  siml=$!; pids+=("$siml")
  # The scenario's launcher ends the run (bounded), then the RTT box (its recorder first).
  timeout 300 tail --pid="$siml" -f /dev/null || { echo "bad_link_encounter: $name: the encounter did not end" >&2; rc=1; }
  t2=$SECONDS
  kill -TERM "$rttl"; wait "$rttl" || { echo "bad_link_encounter: $name: the RTT box reported failures ($dir/rtt.console.log)" >&2; rc=1; }
  kill -TERM "$ipl"; wait "$ipl" || { echo "bad_link_encounter: $name: the IP box reported failures ($dir/ip.console.log)" >&2; rc=1; }
  wait "$siml" || { echo "bad_link_encounter: $name: the scenario's launcher failed ($dir/sim.console.log)" >&2; rc=1; }
  kill -TERM "$link_pid"; wait "$link_pid" || { echo "bad_link_encounter: $name: the $kind link failed ($dir/link.log)" >&2; rc=1; }
  t3=$SECONDS
  ip netns del "$ipns"; ip netns del "$rttns"
  pids=()
  echo "bad_link_encounter: $name: link up and probed in $((t1 - t0)) s, encounter $((t2 - t1)) s, boxes and link stopped in $((t3 - t2)) s" >&2
  "$build/bin/dsaa-report" --recording "$dir/recording.db" --out "$dir/report" >"$dir/report.log" 2>&1 || rc=1
  /usr/bin/python3 "$here/tests/netns/check_bad_link.py" "$dir" "$name" "$2" "$3" || rc=1
  return "$rc"
}

echo "| link | EO requests / answered | correct | RTT -> IP request hop p50 / p99 / max [ms] | IP -> RTT answer hop p50 / p99 / max [ms] | IP <-> RTT over 5 ms | frames dropped IP->RTT / RTT->IP of | request -> answer received p50 / p99 / max [ms] | topic gaps | link round trip p50 / p99 [ms] (UDP probe) |"
echo "|---|---|---|---|---|---|---|---|---|---|"
rc=0
run clean 0 0 || rc=1
run bad 2 1 || rc=1
exit "$rc"
