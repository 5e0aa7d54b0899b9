#!/bin/sh
# The long fuzz runs of docs/fuzzing.md: each target to 1 000 000 executions (DSAA_FUZZ_RUNS)
# from its seed corpus into a fresh corpus <out>/<target>/corpus, findings in
# <out>/<target>/art/, libFuzzer's log and final statistics in <out>/<target>/log, one line per
# target in <out>/summary. For `daa` the seeds are the shared NRC encounters, only read.
#   tests/fuzz/long_run.sh [out dir (/tmp/dsaa_fuzz_long)] [target ...]
set -u
here="$(cd "$(dirname "$0")/../.." && pwd)"
bin="${DSAA_FUZZ_BIN:-$here/build/fuzz/bin}"
out="${1:-/tmp/dsaa_fuzz_long}"
[ $# -gt 0 ] && shift
targets="${*:-radar mavlink daa daidalus_conf config gcs_http}"
mkdir -p "$out"
for t in $targets; do
  rm -rf "${out:?}/$t"
  mkdir -p "$out/$t/corpus" "$out/$t/art"
  # Seeds: tests/fuzz/<target>/; for `daa` the shared NRC encounters, read in place.
  flags="" seeds="$here/tests/fuzz/$t"
  if [ "$t" = daa ]; then flags="-max_len=8192" seeds="$here/../shared/data/encounters/nrc"; fi
  start=$(date +%s)
  # shellcheck disable=SC2086
  "$bin/fuzz_$t" -runs="${DSAA_FUZZ_RUNS:-1000000}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 $flags \
    -artifact_prefix="$out/$t/art/" "$out/$t/corpus" "$seeds" >"$out/$t/log" 2>&1
  rc=$?
  echo "$t rc=$rc seconds=$(($(date +%s) - start)) $(grep number_of_executed_units "$out/$t/log")" >>"$out/summary"
done
