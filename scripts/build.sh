#!/usr/bin/env bash
# Sets up the machine (scripts/setup.sh) and builds everything into build/ (or $DSAA_BUILD_DIR).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DSAA_BUILD_DIR:-$here/build}"
"$here/scripts/setup.sh"
jobs="${DSAA_JOBS:-$(nproc)}"
if [ ! -f "$build/CMakeCache.txt" ]; then
  launcher=()
  # ccache, when the machine has it, makes rebuilds in other build folders (worktrees) cheap.
  if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache); fi
  cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" >/dev/null
fi
cmake --build "$build" -j "$jobs" 2>&1 | grep -E "error|warning: unused|Error|FAILED" || true
# Fail loudly if the build did not complete (grep above only filters the noise).
cmake --build "$build" -j "$jobs" >/dev/null
