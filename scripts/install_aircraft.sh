#!/usr/bin/env bash
# Installs one of the aircraft's boxes (the IP or the RTT computer) from this build as systemd
# services (docs/deployment.md, "The aircraft").
#
#   scripts/install_aircraft.sh --box ip|rtt [--root DIR] [--prefix /opt/dsaa]
#       copies the box's binaries, deploy/ and the web monitor under DIR/PREFIX, its units
#       (deploy/systemd/<box>, generated from deploy/topologies/aircraft_<box>.yaml) into
#       DIR/etc/systemd/system, a default /etc/dsaa/dsaa.env, and the list of Debian runtime
#       packages the binaries need into PREFIX/share/dsaa/debian-packages-<box>.txt. With DIR = /
#       (the default; root): also the `dsaa` account, daemon-reload and enable dsaa-<box>.target.
#   scripts/install_aircraft.sh --units
#       regenerates deploy/systemd/{ip,rtt} from the aircraft topologies (commit the result)
#   scripts/install_aircraft.sh --check DIR
#       the test (ctest test_systemd_units): deploy/systemd is what the topologies generate,
#       both boxes install into the staged root DIR, and systemd-analyze verify accepts every
#       unit there. Exit 77 when systemd-analyze is missing.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${DSAA_BUILD_DIR:-$here/build}"
# shellcheck source=lib/binaries.sh
. "$here/scripts/lib/binaries.sh"
launch="$build/bin/dsaa-launch"
say() { echo "install_aircraft: $*" >&2; }

generate() {  # generate BOX DIR: the box's units for PREFIX /opt/dsaa
  rm -rf "$2"
  "$launch" --topology "$here/deploy/topologies/aircraft_$1.yaml" --bin "$build/bin" --systemd "$2" --box "$1" \
    --prefix /opt/dsaa >/dev/null
}

install_box() {  # install_box BOX ROOT PREFIX
  local box="$1" root="$2" prefix="$3" dest b
  [ "$prefix" = /opt/dsaa ] || { say "the units are generated for /opt/dsaa (--prefix other than that: regenerate them)"; exit 2; }
  dest="$root$prefix"
  mkdir -p "$dest/bin" "$dest/share/dsaa" "$root/etc/systemd/system" "$root/etc/dsaa"
  local bins=()
  for b in $(topology_binaries "$here/deploy/topologies/aircraft_$box.yaml"); do
    [ -x "$build/bin/$b" ] || { say "missing $build/bin/$b: build first (scripts/build.sh)"; exit 1; }
    install -m 0755 "$build/bin/$b" "$dest/bin/$b"
    bins+=("$build/bin/$b")
  done
  # deploy/ without the DDS secrets: each box gets its own identities separately
  # (docs/security.md); the MAVLink passphrase neither.
  (cd "$here" && tar --exclude=deploy/secrets --exclude=deploy/compose -cf - deploy) | tar -C "$dest" -xf -
  if [ -d "$build/share/gcs_web" ]; then mkdir -p "$dest/share"; cp -r "$build/share/gcs_web" "$dest/share/"; fi
  install -m 0644 "$here/deploy/systemd/$box/"* "$root/etc/systemd/system/"
  if [ ! -f "$root/etc/dsaa/dsaa.env" ]; then
    cat >"$root/etc/dsaa/dsaa.env" <<'EOF'
# DSAA services on this box (docs/deployment.md, "The aircraft"): UDP only, on the link to the
# other box; the same domain on both boxes. Per-box overrides: /etc/dsaa/<box>.env.
DSAA_PARTICIPANT_PROFILE=dsaa_participant_udp
DSAA_DDS_INTERFACES=eth1
DSAA_DOMAIN_ID=0
EOF
  fi
  # The Debian packages holding the libraries the binaries load (apt-get install them on the box).
  # (one dpkg -S for all; a library dpkg knows only by its merged-/usr path: a second one)
  local libs owners lib missing=()
  libs="$(shared_libraries "${bins[@]}" | grep -v '/ld-linux')"
  owners="$(echo "$libs" | xargs dpkg -S 2>/dev/null || true)"
  for lib in $libs; do grep -q ": $lib\$" <<<"$owners" || missing+=("$(realpath "$lib")"); done
  if [ ${#missing[@]} -gt 0 ]; then
    owners+=$'\n'"$(dpkg -S "${missing[@]}" 2>/dev/null || true)"
    for lib in "${missing[@]}"; do grep -q ": $lib\$" <<<"$owners" || say "no Debian package holds $lib"; done
  fi
  grep ': /' <<<"$owners" | cut -d: -f1 | tr ',' '\n' | tr -d ' ' | sort -u >"$dest/share/dsaa/debian-packages-$box.txt"
  say "box $box: $(ls "$here/deploy/systemd/$box" | wc -l) units, ${#bins[@]} binaries under $dest; packages: $dest/share/dsaa/debian-packages-$box.txt"
  if [ "$root" = "" ] || [ "$root" = / ]; then
    id dsaa >/dev/null 2>&1 || useradd --system --home-dir /var/lib/dsaa --shell /usr/sbin/nologin dsaa
    if [ -d /run/systemd/system ]; then
      systemctl daemon-reload
      systemctl enable "dsaa-$box.target"
      say "enabled dsaa-$box.target (systemctl start dsaa-$box.target)"
    fi
  fi
}

check() {  # check DIR
  local dir="$1" box rc=0 out
  command -v systemd-analyze >/dev/null || { say "systemd-analyze is missing (scripts/setup.sh installs systemd)"; exit 77; }
  rm -rf "$dir"
  mkdir -p "$dir"
  for box in ip rtt; do
    generate "$box" "$dir/generated/$box"
    if ! diff -ru "$here/deploy/systemd/$box" "$dir/generated/$box"; then
      say "FAIL deploy/systemd/$box differs from what deploy/topologies/aircraft_$box.yaml generates (scripts/install_aircraft.sh --units)"
      rc=1
    fi
    install_box "$box" "$dir/root" /opt/dsaa
  done
  # The staged root is a Debian system: its systemd units (sysinit.target, network-online.target
  # and the rest the units order against) are the ones the systemd package installs.
  mkdir -p "$dir/root/usr/lib/systemd"
  cp -r /usr/lib/systemd/system "$dir/root/usr/lib/systemd/"
  # One run over every unit (each message names its unit); any message fails the check.
  if ! out="$(systemd-analyze verify --root="$dir/root" "$dir"/root/etc/systemd/system/dsaa-* 2>&1)"; then
    say "FAIL systemd-analyze verify:"; echo "$out" >&2; rc=1
  elif [ -n "$out" ]; then
    say "FAIL systemd-analyze verify warns:"; echo "$out" >&2; rc=1
  fi
  [ "$rc" = 0 ] && say "ok: $(ls "$dir"/root/etc/systemd/system/dsaa-* | wc -l) units verified"
  return "$rc"
}

box="" root="/" prefix=/opt/dsaa
case "${1:-}" in
  --units)
    for b in ip rtt; do generate "$b" "$here/deploy/systemd/$b"; done
    say "regenerated deploy/systemd/{ip,rtt}"
    exit 0 ;;
  --check) check "${2:?--check DIR}"; exit $? ;;
esac
while [ $# -gt 0 ]; do
  case "$1" in
    --box) box="$2"; shift 2 ;;
    --root) root="$2"; shift 2 ;;
    --prefix) prefix="$2"; shift 2 ;;
    *) echo "usage: scripts/install_aircraft.sh --box ip|rtt [--root DIR] [--prefix /opt/dsaa] | --units | --check DIR" >&2; exit 2 ;;
  esac
done
case "$box" in ip|rtt) ;; *) echo "install_aircraft: --box ip|rtt is required" >&2; exit 2 ;; esac
install_box "$box" "${root%/}" "$prefix"
