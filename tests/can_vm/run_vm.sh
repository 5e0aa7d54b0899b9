#!/usr/bin/env bash
# Boots a small VM with a CAN-capable kernel and runs the CAN tests inside it.
#   tests/can_vm/run_vm.sh BUILD_DIR SOURCE_DIR           the tests (ctest test_can_vm)
#   tests/can_vm/run_vm.sh BUILD_DIR SOURCE_DIR --bench   bench_can_bridge instead
# Kernel and modules: the linux-image-amd64 package's (its /boot/vmlinuz-<v> and
# /lib/modules/<v>, whatever the host runs). Initramfs: busybox-static, can.ko, can-raw.ko,
# can-dev.ko, vcan.ko, iproute2's ip, can-utils' candump and cansend, the test binaries and
# the services and dsaa-launch with their shared libraries at their build paths,
# deploy/{qos,config,can,topologies}.
# Exit: 0 all passed, 1 a failure, 77 skipped (qemu-system-x86_64 cannot run here).
# The console log is kept in BUILD_DIR/Testing/can_vm/console.log.
set -euo pipefail
build="$(cd "$1" && pwd)"
src="$(cd "$2" && pwd)"
# shellcheck source=../../scripts/lib/binaries.sh
. "$src/scripts/lib/binaries.sh"
mode="${3:-test}"
out="$build/Testing/can_vm"
mkdir -p "$out"

skip() { echo "test_can_vm: SKIPPED: $*"; exit 77; }
fail() { echo "test_can_vm: FAILED: $*"; exit 1; }

command -v qemu-system-x86_64 >/dev/null 2>&1 || skip "qemu-system-x86_64 is not installed (scripts/setup.sh installs qemu-system-x86)"
qemu-system-x86_64 -version >/dev/null 2>&1 || skip "qemu-system-x86_64 does not run here"
# From here on a problem is a failure: a VM that does not boot under software emulation is one.

# shellcheck source=vm_image.sh
. "$src/tests/can_vm/vm_image.sh"
can_modules=(kernel/net/can/can.ko kernel/net/can/can-raw.ko kernel/drivers/net/can/dev/can-dev.ko kernel/drivers/net/can/vcan.ko)
vm_kernel "${can_modules[@]}" || fail "no kernel with CAN modules: install linux-image-amd64 (scripts/setup.sh)"
kver="$vm_kver"

work="$(mktemp -d /tmp/dsaa_can_vm.XXXXXX)"
trap 'rm -rf "$work"' EXIT
root="$work/root"
vm_root "$root"
vm_add_modules "$root" "${can_modules[@]}"

# Binaries at their own paths, with their shared libraries.
bins=("$build/bin/can_bridge" "$build/bin/fcc_sim" "$build/bin/dsaa-launch" "$build/bin/scenario" "$build/bin/navigation"
      "$(command -v candump)" "$(command -v cansend)" "$(command -v ip)")
if [ "$mode" = "--bench" ]; then
  # bench_can too: the codec's figure inside the VM against the host's gives the emulation's slowdown.
  bins+=("$build/bench/bench_can_bridge" "$build/bench/bench_can")
  run="$build/bench/bench_can || rc=1; $build/bench/bench_can_bridge || rc=1"
else
  bins+=("$build/tests/test_can_socket" "$build/tests/test_can_vm_peer")
  run="$build/tests/test_can_socket || rc=1; $build/tests/test_can_vm_peer || rc=1"
fi
for b in "${bins[@]}"; do [ -x "$b" ] || fail "$b is not built / installed"; done
vm_add_binaries "$root" "${bins[@]}"
mkdir -p "$root$src/deploy"
cp -r "$src/deploy/qos" "$src/deploy/config" "$src/deploy/can" "$src/deploy/topologies" "$root$src/deploy/"

{ vm_init_header; cat <<INIT
ip link add dev vcan0 type vcan && ip link set vcan0 up
ip link add dev can0 type vcan && ip link set can0 up   # the deploy configs' interface, for the launcher's run
echo "DSAA-VM-BOOTED kernel \$(uname -r), \$(nproc) CPUs"
cd /tmp
rc=0
$run
echo "DSAA-VM-RESULT \$rc"
poweroff -f
INIT
} > "$root/init"
chmod +x "$root/init"
vm_pack "$root" "$work/initrd.cpio"

echo "test_can_vm: kernel $kver, initramfs $(du -m "$work/initrd.cpio" | cut -f1) MB, booting qemu (TCG)"
t0=$(date +%s)
vm_qemu "$work/initrd.cpio" 2 2048
timeout 330 "${vm_qemu[@]}" </dev/null > "$out/console.log" 2>&1 || true
t1=$(date +%s)
grep -aE "DSAA-VM|\[ *(OK|FAILED|SKIPPED|PASSED) *\]|Failure|error:|BM_|Benchmark|VM host" "$out/console.log" || true
echo "test_can_vm: VM ran $((t1 - t0)) s; console log $out/console.log"
grep -q "DSAA-VM-BOOTED" "$out/console.log" || fail "the VM did not boot (see $out/console.log)"
grep -q "SKIPPED \]" "$out/console.log" && fail "a test skipped inside the VM (see $out/console.log)"
grep -q "DSAA-VM-RESULT 0" "$out/console.log" || fail "tests failed inside the VM (see $out/console.log)"
echo "test_can_vm: PASSED"
