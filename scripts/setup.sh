#!/usr/bin/env bash
# Installs every Debian package DSAA needs. Idempotent, and quiet when all is present.
# Usage: scripts/setup.sh            (root, or a user with sudo)
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libopencv-dev libeigen3-dev libaravis-dev libusb-1.0-0-dev aravis-tools-cli
  libspdlog-dev libfmt-dev libyaml-cpp-dev libsqlite3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libwebsocketpp-dev libasio-dev libssl-dev
  can-utils iproute2 procps
  chromium
  python3-numpy python3-matplotlib python3-yaml
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Node.js and npm (web monitor tests): the machine image may carry its own build of Node.js;
# take Debian's only when there is none.
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)

install_npm() {
  # npm packages of the web monitor and its tests (package-lock.json pins them).
  local here
  here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  for dir in "$here/services/gcs_gateway/web" "$here/tests/gcs"; do
    if [ -f "$dir/package.json" ] && [ ! -d "$dir/node_modules" ]; then
      echo "setup: npm install in ${dir#$here/}"
      (cd "$dir" && npm install --no-audit --no-fund --loglevel=error >/dev/null)
    fi
  done
}

if [ ${#missing[@]} -eq 0 ]; then
  install_npm
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  SUDO="sudo"
fi
echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
install_npm
echo "setup: done"
