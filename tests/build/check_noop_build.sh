#!/bin/sh
# A second build with nothing changed does nothing: asks make, without building (`make -n`, a
# dry run: the tree is not touched while other tests run), what a `cmake --build` of the
# already built tree would do, and fails, listing the steps, if it would compile, link,
# generate or run any custom command. Usage: check_noop_build.sh <build dir>
set -u
[ -f "$1/Makefile" ] || { echo "no Makefile in $1 (this check knows the Unix Makefiles generator)"; exit 1; }
out=$(make -n -C "$1" 2>&1)
rc=$?
if [ $rc -ne 0 ]; then
  echo "make -n -C $1 failed ($rc):"; echo "$out" | tail -20; exit 1
fi
steps=$(echo "$out" | grep -E 'cmake_echo_color .*(Building|Linking|Generating|Performing|Running|DDS Security|fuzz targets)' || true)
if [ -n "$steps" ]; then
  echo "a build with nothing changed would still do something (run the suite on a built tree: scripts/build.sh first):"
  echo "$steps" | sed 's/.*cmake_echo_color[^"]*//' | head -40
  exit 1
fi
echo "no-op build: nothing would be rebuilt or re-run"
