#!/bin/sh
# Source coverage of the fuzz targets over a corpus (docs/fuzzing.md): builds tests/fuzz/src
# for llvm-cov into build/fuzz-cov, runs each target once over every input of its corpus
# (the committed seeds, plus <extra>/<target>/corpus or <extra>/<target>/ when given, e.g. a
# long run's corpora), and
# prints llvm-cov's line and branch coverage of the sources each target exists for.
#   tests/fuzz/coverage.sh [extra corpus root]
set -eu
here="$(cd "$(dirname "$0")/../.." && pwd)"
out="$here/build/fuzz-cov"
extra="${1:-}"
cmake -S "$here/tests/fuzz/src" -B "$out" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 \
  -DDSAA_FUZZ_COVERAGE=ON >/dev/null
cmake --build "$out" -j "${DSAA_JOBS:-2}" >/dev/null
sources() {  # what each target exists for (a pattern on llvm-cov's file names)
  case $1 in
    radar) echo 'common/radar/src/protocol\.cpp' ;;
    mavlink) echo 'common/mavlink/src/(frame|messages|signing|uplink)\.cpp' ;;
    daa) echo 'common/daa/src/(daa_file|units)\.cpp' ;;
    daidalus_conf) echo 'common/avoid/src/alerting\.cpp' ;;
    config) echo 'common/config/src/config\.cpp' ;;
    gcs_http) echo 'services/gcs_gateway/web_policy\.cpp' ;;
  esac
}
echo "file: regions, lines, branches covered"
for t in radar mavlink daa daidalus_conf config gcs_http; do
  dirs="$here/tests/fuzz/$t"
  if [ -n "$extra" ] && [ -d "$extra/$t/corpus" ]; then dirs="$dirs $extra/$t/corpus"
  elif [ -n "$extra" ] && [ -d "$extra/$t" ]; then dirs="$dirs $extra/$t"; fi
  rm -f "$out/$t".prof*
  # shellcheck disable=SC2086
  LLVM_PROFILE_FILE="$out/$t.profraw" "$out/bin/fuzz_$t" -runs=0 $dirs >/dev/null 2>&1
  llvm-profdata-14 merge -sparse "$out/$t.profraw" -o "$out/$t.profdata"
  echo "== $t ($(find $dirs -type f | wc -l) inputs)"
  llvm-cov-14 report "$out/bin/fuzz_$t" -instr-profile="$out/$t.profdata" | \
    awk -v re="$(sources $t)" '$1 ~ re { f = $1; sub(/.*\/(common|services)\//, "", f); print f ": " $4 ", " $(NF-3) ", " $NF }'
done
