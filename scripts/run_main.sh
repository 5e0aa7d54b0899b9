#!/usr/bin/env bash
# The main job: set up, build, run the simulated flight encounter end to end with every
# service as its own process, then evaluate the recording and print where the report is.
#   scripts/run_main.sh [--topology FILE] [--out DIR] [--no-build]
# Unsecured by default (the main topology's dds_security: false, docs/security.md says why);
# DSAA_DDS_SECURITY=on in the environment runs it secured. --no-build: the build directory as it is.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DSAA_BUILD_DIR:-$here/build}"
topology="$here/deploy/topologies/main.yaml"
out="$here/out/main"
build_first=1
while [ $# -gt 0 ]; do
  case "$1" in
    --topology) topology="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --no-build) build_first=0; shift ;;
    *) echo "usage: scripts/run_main.sh [--topology FILE] [--out DIR] [--no-build]" >&2; exit 2 ;;
  esac
done
if [ "$build_first" = 1 ]; then "$here/scripts/build.sh"; fi
rm -rf "$out"
mkdir -p "$out"
export DSAA_RECORDING_PATH="$out/recording.db"
# A failed run (a service died beyond its restarts) still gets its report: the recording says
# what happened; the script then exits with the launcher's code.
rc=0
"$build/bin/dsaa-launch" --topology "$topology" --out "$out" || rc=$?
if [ -x "$build/bin/dsaa-report" ] && [ -f "$out/recording.db" ]; then
  "$build/bin/dsaa-report" --recording "$out/recording.db" --out "$out/report"
  echo "report: $out/report/index.html"
else
  echo "run logs: $out/logs, health summary: $out/health_summary.csv"
fi
if [ "$rc" -ne 0 ]; then
  echo "run_main: the launcher reported failures (exit $rc): see $out/logs" >&2
fi
exit "$rc"
