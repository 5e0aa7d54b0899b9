#!/usr/bin/env bash
# A bad Ethernet link made by the kernel's netem qdisc, for a host kernel without it
# (docs/deployment.md, "Two boxes under a bad network"): a qemu VM (TCG) with Debian's
# linux-image-amd64 kernel bridges two virtio-net NICs, each on a TAP device of the host, and
# delays and drops on each NIC's egress with `tc qdisc add dev ethX root netem delay D loss L`.
#
#   netem_vm.sh SRC_DIR --delay-ms 2 --loss-pct 1 --stats FILE [--console FILE]
#
# Makes the TAP devices dsaa_la (the NIC with MAC 52:54:00:d5:a0:01) and dsaa_lb (…:02) in the
# calling namespace (the caller moves them where it wants them), prints "ready" once the VM's
# bridge and both qdiscs are up, and on SIGTERM asks the VM for `tc -s qdisc` and writes to
# --stats the frames sent and dropped per direction (a_to_b: dsaa_la -> dsaa_lb, netem on the
# NIC towards dsaa_lb), in link_emulator.py's keys. The VM's console goes to --console.
# Exit: 0 the statistics written, 1 a failure, 77 qemu-system-x86_64 or a kernel with netem
# and the bridge cannot be had here (the caller falls back to link_emulator.py).
set -euo pipefail
src="$(cd "$1" && pwd)"
shift
delay=2 loss=1 stats="" console=""
while [ $# -gt 0 ]; do
  case "$1" in
    --delay-ms) delay="$2" ;;
    --loss-pct) loss="$2" ;;
    --stats) stats="$2" ;;
    --console) console="$2" ;;
    *) echo "netem_vm: unknown argument '$1'" >&2; exit 1 ;;
  esac
  shift 2
done
num='^[0-9]+([.][0-9]+)?$'
[[ "$delay" =~ $num && "$loss" =~ $num ]] && awk -v d="$delay" -v l="$loss" 'BEGIN { exit !(d <= 1000 && l <= 100) }' ||
  { echo "netem_vm: --delay-ms must be in [0, 1000] and --loss-pct in [0, 100] (got '$delay', '$loss')" >&2; exit 1; }
[ -n "$stats" ] || { echo "netem_vm: --stats FILE is required" >&2; exit 1; }
skip() { echo "netem_vm: cannot run: $*" >&2; exit 77; }
command -v qemu-system-x86_64 >/dev/null 2>&1 || skip "qemu-system-x86_64 is not installed (scripts/setup.sh installs qemu-system-x86)"
qemu-system-x86_64 -version >/dev/null 2>&1 || skip "qemu-system-x86_64 does not run here"
[ -c /dev/net/tun ] || skip "no /dev/net/tun"
tc_bin="$(command -v tc)" || skip "iproute2's tc is not installed (scripts/setup.sh)"
ip_bin="$(command -v ip)" || skip "iproute2's ip is not installed (scripts/setup.sh)"

# shellcheck source=../../scripts/lib/binaries.sh
. "$src/scripts/lib/binaries.sh"
# shellcheck source=../can_vm/vm_image.sh
. "$src/tests/can_vm/vm_image.sh"
modules=(kernel/drivers/virtio/virtio_pci.ko kernel/drivers/net/virtio_net.ko kernel/net/bridge/bridge.ko kernel/net/sched/sch_netem.ko)
vm_kernel "${modules[@]}" || skip "no /boot/vmlinuz-<v> with virtio_pci, virtio_net, bridge and sch_netem modules (scripts/setup.sh installs linux-image-amd64)"

work="$(mktemp -d /tmp/dsaa_netem_vm.XXXXXX)"
qemu_pid=""
cleanup() {
  [ -n "$qemu_pid" ] && kill -TERM "$qemu_pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
root="$work/root"
vm_root "$root"
vm_add_modules "$root" "${modules[@]}"
vm_add_binaries "$root" "$tc_bin" "$ip_bin"

# The VM's init: the bridge (no STP, no forwarding delay, no multicast snooping: DDS discovery is
# multicast and no IGMP querier runs), netem on both egresses, then it waits on its console for
# "stats" and answers with the qdiscs' counters between DSAA-VM-STATS markers.
{ vm_init_header; cat <<INIT
sysctl -q -w net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1
nic() { for d in /sys/class/net/eth*; do [ "\$(cat \$d/address)" = "\$1" ] && basename \$d; done; }
a=\$(nic 52:54:00:d5:a0:01) b=\$(nic 52:54:00:d5:a0:02)
[ -n "\$a" ] && [ -n "\$b" ] || echo "DSAA-VM-ERROR no virtio-net NICs (\$(ls /sys/class/net))"
$ip_bin link add br0 type bridge stp_state 0 forward_delay 0 mcast_snooping 0
for n in \$a \$b; do $ip_bin link set \$n master br0 && $ip_bin link set \$n up || echo "DSAA-VM-ERROR \$n not bridged"; done
$ip_bin link set br0 up
# netem draws its losses from the kernel's random numbers (6.1's netem has no seed): they do not repeat.
for n in \$b \$a; do $tc_bin qdisc add dev \$n root netem delay ${delay}ms loss ${loss}% || echo "DSAA-VM-ERROR netem on \$n"; done
clock="clocksource \$(cat /sys/devices/system/clocksource/clocksource0/current_clocksource), clockevent \$(cat /sys/devices/system/clockevents/clockevent0/current_device)"
echo "DSAA-VM-READY a=\$a b=\$b kernel \$(uname -r), \$clock: \$($tc_bin qdisc show dev \$b)"
while read -r cmd; do [ "\$cmd" = stats ] && break; done
echo "DSAA-VM-STATS a_to_b \$($tc_bin -s qdisc show dev \$b | tr '\n' ' ')"
echo "DSAA-VM-STATS b_to_a \$($tc_bin -s qdisc show dev \$a | tr '\n' ' ')"
echo "DSAA-VM-END"
poweroff -f
INIT
} > "$root/init"
chmod +x "$root/init"
vm_pack "$root" "$work/initrd.cpio"

[ -n "$console" ] || console="$work/console.log"
mkfifo "$work/serial"
exec 3<>"$work/serial"   # held open: the VM's console input, "stats" is written to it
vm_qemu "$work/initrd.cpio" 1 256
# SCHED_FIFO 50 when it can (as link_emulator.py): on a loaded machine a time-shared qemu adds
# tens of ms to a frame. Its one vCPU idles between frames; the kernel's RT throttling (95 %)
# bounds a runaway.
rt=(chrt -f 50)
"${rt[@]}" true 2>/dev/null || { echo "netem_vm: running qemu without SCHED_FIFO (chrt -f 50 refused)" >&2; rt=(); }
"${rt[@]}" "${vm_qemu[@]}" -netdev tap,id=la,ifname=dsaa_la,script=no,downscript=no -device virtio-net-pci,netdev=la,mac=52:54:00:d5:a0:01 \
  -netdev tap,id=lb,ifname=dsaa_lb,script=no,downscript=no -device virtio-net-pci,netdev=lb,mac=52:54:00:d5:a0:02 \
  <"$work/serial" >"$console" 2>&1 &
qemu_pid=$!

stop=0
trap 'stop=1' TERM INT
# Booting under TCG takes ~5 s on an idle machine; allow for a loaded one.
for _ in $(seq 1200); do
  grep -aq "DSAA-VM-READY" "$console" && break
  kill -0 "$qemu_pid" 2>/dev/null || { echo "netem_vm: qemu ended before the VM was ready ($console)" >&2; exit 1; }
  [ "$stop" = 1 ] && exit 1
  sleep 0.1
done
grep -aq "DSAA-VM-READY" "$console" || { echo "netem_vm: the VM was not ready within 120 s ($console)" >&2; exit 1; }
if grep -aq "DSAA-VM-ERROR\|DSAA-VM insmod" "$console"; then
  echo "netem_vm: the VM could not make the link: $(grep -a "DSAA-VM-ERROR\|DSAA-VM insmod" "$console" | tr '\n' ' ')" >&2; exit 1
fi
echo "ready $(grep -a "DSAA-VM-READY" "$console" | tr -d '\r')"

while [ "$stop" = 0 ] && kill -0 "$qemu_pid" 2>/dev/null; do sleep 0.2; done
kill -0 "$qemu_pid" 2>/dev/null || { echo "netem_vm: qemu ended before it was asked for the statistics ($console)" >&2; exit 1; }
echo stats >&3
for _ in $(seq 300); do grep -aq "DSAA-VM-END" "$console" && break; sleep 0.1; done
grep -aq "DSAA-VM-END" "$console" || { echo "netem_vm: the VM did not give its statistics within 30 s ($console)" >&2; exit 1; }
# "Sent 123 bytes 4 pkt (dropped 5, overlimits 0 requeues 0)": frames sent on, and dropped by, the egress.
tr -d '\r' < "$console" | awk '
  /^DSAA-VM-STATS/ { d = $2; for (i = 3; i <= NF; i++) { if ($i == "Sent") sent[d] = $(i + 3); if ($i == "(dropped") { x = $(i + 1); sub(",", "", x); drop[d] = x } } }
  END { if (!("a_to_b" in sent) || !("b_to_a" in sent) || !("a_to_b" in drop) || !("b_to_a" in drop)) exit 1
        print "relayed_a_to_b " sent["a_to_b"]; print "relayed_b_to_a " sent["b_to_a"]
        print "dropped_a_to_b " drop["a_to_b"]; print "dropped_b_to_a " drop["b_to_a"] }' > "$stats" ||
  { echo "netem_vm: no qdisc counters in the VM's answer ($console)" >&2; exit 1; }
for _ in $(seq 100); do kill -0 "$qemu_pid" 2>/dev/null || break; sleep 0.1; done
wait "$qemu_pid" 2>/dev/null || true
qemu_pid=""
