#!/bin/sh
# A second build with nothing changed does nothing: runs `cmake --build` on the already built
# tree and fails, listing the steps, if any target was rebuilt or any command re-run.
# Usage: check_noop_build.sh <build dir>
set -u
out=$(cmake --build "$1" -j2 2>&1)
rc=$?
if [ $rc -ne 0 ]; then
  echo "cmake --build $1 failed ($rc):"; echo "$out" | tail -20; exit 1
fi
steps=$(echo "$out" | grep -v -E 'Built target|^Consolidate compiler generated dependencies|^$' || true)
if [ -n "$steps" ]; then
  echo "a build with nothing changed still did something (the first build of a fresh tree may; run the suite after scripts/build.sh):"
  echo "$steps" | head -40
  exit 1
fi
echo "no-op build: nothing rebuilt, nothing re-run"
