#!/bin/sh
# Source coverage of the fuzz targets over a corpus (docs/fuzzing.md): builds tests/fuzz/src
# for llvm-cov into build/fuzz-cov, runs each target once over every input of its corpus
# (the committed seeds, plus <extra>/<target>/ when given, e.g. a long run's corpus), and
# prints llvm-cov's line and branch coverage of the sources each target exists for.
#   tests/fuzz/coverage.sh [extra corpus root]
set -eu
here="$(cd "$(dirname "$0")/../.." && pwd)"
out="$here/build/fuzz-cov"
extra="${1:-}"
cmake -S "$here/tests/fuzz/src" -B "$out" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 \
  -DDSAA_FUZZ_COVERAGE=ON >/dev/null
cmake --build "$out" -j "${DSAA_JOBS:-2}" >/dev/null
sources() {
  case $1 in
    radar) echo common/radar/src/protocol.cpp ;;
    mavlink) echo common/mavlink/src/frame.cpp common/mavlink/src/messages.cpp common/mavlink/src/signing.cpp common/mavlink/src/uplink.cpp ;;
    daa) echo common/daa/src/daa_file.cpp common/daa/src/units.cpp ;;
    daidalus_conf) echo common/avoid/src/alerting.cpp ;;
    config) echo common/config/src/config.cpp ;;
    gcs_http) echo services/gcs_gateway/web_policy.cpp ;;
  esac
}
for t in radar mavlink daa daidalus_conf config gcs_http; do
  dirs="$here/tests/fuzz/$t"
  if [ -n "$extra" ] && [ -d "$extra/$t" ]; then dirs="$dirs $extra/$t"; fi
  rm -f "$out/$t".prof*
  # shellcheck disable=SC2086
  LLVM_PROFILE_FILE="$out/$t.profraw" "$out/bin/fuzz_$t" -runs=0 $dirs >/dev/null 2>&1
  llvm-profdata-14 merge -sparse "$out/$t.profraw" -o "$out/$t.profdata"
  files=""
  for f in $(sources $t); do files="$files $here/$f"; done
  echo "== $t ($(find $dirs -type f | wc -l) inputs)"
  # shellcheck disable=SC2086
  llvm-cov-14 report "$out/bin/fuzz_$t" -instr-profile="$out/$t.profdata" $files | sed -n '1p;3,$p' | \
    awk '{ print $1, "regions", $4, "lines", $(NF-3), "branches", $NF }' | sed "s|$here/||"
done
