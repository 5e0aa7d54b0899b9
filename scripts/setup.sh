#!/usr/bin/env bash
# Installs every Debian package DSAA needs. Idempotent, and quiet when all is present.
# Usage: scripts/setup.sh            (root, or a user with sudo)
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  cyclonedds-dev cyclonedds-tools
  libopencv-dev libeigen3-dev libaravis-dev libusb-1.0-0-dev aravis-tools-cli
  libspdlog-dev libfmt-dev libyaml-cpp-dev libsqlite3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-14 libfuzzer-14-dev libclang-rt-14-dev
  libwebsocketpp-dev libasio-dev libssl-dev openssl
  can-utils iproute2 procps
  qemu-system-x86 linux-image-amd64 busybox-static cpio util-linux
  podman podman-compose runc containernetworking-plugins golang-github-containernetworking-plugin-dnsname iptables
  systemd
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

secrets() {
  # The MAVLink link is signed by default (deploy/config/gcs_gateway.yaml): a random passphrase,
  # made once, readable by its owner only, never committed (.gitignore). Give the GCS the same.
  local here f
  here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  f="$here/deploy/secrets/mavlink_passphrase"
  if [ ! -s "$f" ]; then
    mkdir -p "$(dirname "$f")"
    (umask 077 && head -c 24 /dev/urandom | base64 > "$f")
    echo "setup: made the MAVLink signing passphrase $f (give it to the GCS)"
  fi
  # DDS Security: the CA, each service's certificate, the signed governance and permissions
  # (deploy/security/permissions.yaml; docs/security.md). Kept when current.
  /usr/bin/python3 "$here/scripts/dds_secrets.py"
}

loopback() {
  # The scene projector's GigE Vision cameras (127.0.0.11-14) and the camera pipeline test's
  # (127.0.0.21-23) need their addresses on lo: Aravis' fake camera binds only to an address an
  # interface has. Root only (CAP_NET_ADMIN); quiet when present.
  local here
  here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  if [ "$(id -u)" -eq 0 ] && command -v ip >/dev/null 2>&1; then
    sh "$here/services/scene_projector/setup_loopback.sh" 11 4 >/dev/null
    sh "$here/services/scene_projector/setup_loopback.sh" 21 3 >/dev/null
  else
    echo "setup: not root: run services/scene_projector/setup_loopback.sh as root for the camera simulation" >&2
  fi
}

if [ ${#missing[@]} -eq 0 ]; then
  install_npm
  loopback
  secrets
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
loopback
secrets
echo "setup: done"
