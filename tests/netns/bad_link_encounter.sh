#!/usr/bin/env bash
# The main job's encounter split over two network namespaces, the IP box (compose_ip.yaml:
# cameras, eo_detection, the scene projector) and the RTT box (compose_rtt.yaml and
# compose_sim.yaml: radar, navigation, fusion, avoidance, the recorder, radar_sim, the
# scenario), joined by tests/netns/link_emulator.py: once a clean link (no delay, no loss),
# once 2 ms delay and 1 % loss each way (netem's `delay 2ms loss 1%`, for a kernel without
# netem). Prints per run the EO requests and answers and the IP <-> RTT hops from dsaa-report
# (docs/deployment.md, "Two boxes under a bad network"), and checks (ctest test_netns_bad_link):
# every EO request answered and no service dead in both runs; the clean link's hops p99 < 5 ms;
# on the bad link the request hop's median at least the 2 ms delay and under 5 ms (the emulator
# is in the path and a sample that is not lost crosses in time), frames dropped on it.
#   tests/netns/bad_link_encounter.sh [OUT]     (root; OUT default /tmp/dsaa_bad_link; exit 77 not root)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${DSAA_BUILD_DIR:-$here/build}"
out="${1:-/tmp/dsaa_bad_link}"
[ "$(id -u)" = 0 ] || { echo "bad_link_encounter: needs root (ip netns)" >&2; exit 77; }
ipns="dsaa_blip_$$" rttns="dsaa_blrtt_$$"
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

run() {  # run NAME DELAY_MS LOSS_PCT
  local name="$1" dir="$out/$1" le ipl rttl siml rc=0
  rm -rf "$dir"; mkdir -p "$dir"
  ip netns add "$ipns"; ip netns add "$rttns"
  ip -n "$ipns" link set lo up; ip -n "$rttns" link set lo up
  ip netns exec "$ipns" sh "$here/services/scene_projector/setup_loopback.sh" 11 4 >/dev/null
  /usr/bin/python3 "$here/tests/netns/link_emulator.py" "$ipns" 10.215.1.1/24 "$rttns" 10.215.1.2/24 \
    --delay-ms "$2" --loss-pct "$3" --stats "$dir/link_stats.txt" >"$dir/link.log" 2>&1 &
  le=$!; pids+=("$le")
  timeout 10 sh -c "until grep -q ready '$dir/link.log'; do sleep 0.1; done"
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
  kill -TERM "$rttl"; wait "$rttl" || { echo "bad_link_encounter: $name: the RTT box reported failures ($dir/rtt.console.log)" >&2; rc=1; }
  kill -TERM "$ipl"; wait "$ipl" || { echo "bad_link_encounter: $name: the IP box reported failures ($dir/ip.console.log)" >&2; rc=1; }
  wait "$siml" || { echo "bad_link_encounter: $name: the scenario's launcher failed ($dir/sim.console.log)" >&2; rc=1; }
  kill -TERM "$le"; wait "$le" || true
  ip netns del "$ipns"; ip netns del "$rttns"
  pids=()
  "$build/bin/dsaa-report" --recording "$dir/recording.db" --out "$dir/report" >"$dir/report.log" 2>&1 || rc=1
  /usr/bin/python3 "$here/tests/netns/check_bad_link.py" "$dir" "$name" "$2" "$3" || rc=1
  return "$rc"
}

echo "| link | EO requests / answered | correct | RTT -> IP request hop p50 / p99 / max [ms] | IP -> RTT answer hop p50 / p99 / max [ms] | IP <-> RTT over 5 ms | frames dropped IP->RTT / RTT->IP of |"
echo "|---|---|---|---|---|---|---|"
rc=0
run clean 0 0 || rc=1
run bad 2 1 || rc=1
exit "$rc"
