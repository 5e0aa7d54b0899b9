#!/bin/sh
# The short fuzz run of the test suite (tests/fuzz/CMakeLists.txt, docs/fuzzing.md): one
# libFuzzer target for a bounded time, from its committed seed corpus into a fresh work corpus.
# Fails on any crash, leak, sanitizer report, timeout or out-of-memory (the input is kept in
# <work>/artifacts/), and when the target is missing. The suite's run is reproducible: libFuzzer
# seed DSAA_FUZZ_SEED (1; 0 = a random seed, as the long runs use), so a finding of one run is
# found again, not a test that fails at random.
#   run_short.sh <fuzzer> <seed corpus dir> <work dir> <seconds> [libFuzzer flag ...]
set -eu
fuzzer=$1 seeds=$2 work=$3 secs=$4
shift 4
if [ ! -x "$fuzzer" ]; then
  echo "fuzz: $fuzzer is missing: build the tree first (scripts/build.sh builds the fuzz targets with clang-14)" >&2
  exit 1
fi
if [ ! -d "$seeds" ] || [ -z "$(ls -A "$seeds")" ]; then
  echo "fuzz: no seed corpus in $seeds" >&2
  exit 1
fi
rm -rf "$work"
mkdir -p "$work/corpus" "$work/artifacts"
exec "$fuzzer" -seed="${DSAA_FUZZ_SEED:-1}" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 "$@" \
  -artifact_prefix="$work/artifacts/" "$work/corpus" "$seeds"
