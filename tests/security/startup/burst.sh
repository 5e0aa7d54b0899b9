#!/usr/bin/env bash
# The secured start-up experiment of docs/security.md ("Start-up"): N secured navigation services
# started at the same moment on DDS domain DOMAIN, LOAD busy loops beside them, stopped after
# WAIT_S; then what their logs say (analyse.py) and the UDP datagrams their sockets dropped.
#   tests/security/startup/burst.sh N DOMAIN OUTDIR WAIT_S [LOAD]
# DSAA_DDS_JOIN_CHECK=off in the environment: without the join check (the bare Fast DDS 2.9.1
# behaviour). DSAA_QOS_FILE: another QoS file (e.g. one without the 4 MB socket buffers).
set -euo pipefail
n=$1; dom=$2; out=$3; wait_s=$4; load=${5:-0}
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
bin="${DSAA_BUILD_DIR:-$here/build}/bin"
rm -rf "$out"; mkdir -p "$out"
export DSAA_DDS_SECURITY=on
loops=(); pids=()
cleanup() { for p in "${loops[@]}" "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
for _ in $(seq 1 "$load"); do ( while :; do :; done ) & loops+=($!); done
for i in $(seq 1 "$n"); do
  "$bin/navigation" --config "$here/deploy/config/navigation.yaml" --name "nav$i" --domain "$dom" --log-level debug \
    > "$out/nav$i.log" 2>&1 &
  pids+=($!)
done
sleep "$wait_s"
/usr/bin/python3 "$here/tests/security/startup/drops.py" "${pids[@]}"
kill -TERM "${pids[@]}" 2>/dev/null || true
wait "${pids[@]}" 2>/dev/null || true
/usr/bin/python3 "$here/tests/security/startup/analyse.py" "$out" "$n"
