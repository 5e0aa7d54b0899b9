#!/usr/bin/env bash
# The test command: set up, build, run every test with ctest (unit, multi-process, browser).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DSAA_BUILD_DIR:-$here/build}"
"$here/scripts/build.sh"
cd "$build"
ctest --output-on-failure -j "${DSAA_TEST_JOBS:-2}" --timeout 600 "$@"
