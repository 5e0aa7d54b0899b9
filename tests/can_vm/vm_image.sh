# The initramfs of the test VMs (sourced; needs scripts/lib/binaries.sh): Debian's
# linux-image-amd64 kernel booted by qemu-system-x86_64 under TCG with busybox-static as its
# userland. Shared by tests/can_vm/run_vm.sh (the CAN VM) and tests/netns/netem_vm.sh (the
# bridge with netem between the two boxes' namespaces).
#
#   vm_kernel REL...          sets vm_kver and vm_mods: the newest /lib/modules/<v> that has every
#                             module REL (paths under it) and a /boot/vmlinuz-<v>; 1 if none
#   vm_root ROOT              the skeleton: busybox, /etc/passwd, /etc/hosts, the mount points
#   vm_add_modules ROOT REL...   the modules and what modules.dep says they need, in load order
#                             (ROOT/modules/order), for vm_init_header's insmod loop
#   vm_add_binaries ROOT BIN...  the binaries at their own paths (debug info stripped) with
#                             their shared libraries
#   vm_init_header            the first lines of ROOT/init: busybox applets, /proc /sys /dev
#                             /dev/shm /tmp, the modules loaded (a failure printed), lo up
#   vm_pack ROOT CPIO         the newc archive qemu's -initrd takes
#   vm_qemu CPIO CPUS MEM_MB [KERNEL_ARGS]  sets the array vm_qemu: qemu-system-x86_64 under TCG booting
#                             vm_kver's kernel with CPIO, its serial console on stdio, no other
#                             device (append yours: -netdev, -device)

vm_kernel() {
  local d v m ok
  vm_kver=""
  for d in /lib/modules/*; do
    v="$(basename "$d")"
    [ -r "/boot/vmlinuz-$v" ] || continue
    ok=1
    for m in "$@"; do [ -f "$d/$m" ] || ok=0; done
    [ "$ok" = 1 ] && vm_kver="$v"
  done
  vm_mods="/lib/modules/$vm_kver"
  [ -n "$vm_kver" ]
}

vm_root() {
  local root="$1"
  mkdir -p "$root"/{bin,proc,sys,dev,tmp,etc,modules,usr/bin,usr/sbin}
  cp /bin/busybox "$root/bin/busybox"
  echo "root:x:0:0:root:/tmp:/bin/sh" > "$root/etc/passwd"
  echo "127.0.0.1 localhost" > "$root/etc/hosts"
  : > "$root/modules/order"
}

vm_add_modules() {
  local root="$1" m
  shift
  _vm_order=()
  for m in "$@"; do _vm_add_module "$m"; done
  for m in "${_vm_order[@]}"; do
    grep -qx "$(basename "$m")" "$root/modules/order" && continue
    cp "$vm_mods/$m" "$root/modules/"
    basename "$m" >> "$root/modules/order"
  done
}

_vm_add_module() {  # REL: its dependencies first (modules.dep), then itself, each once
  local rel="$1" dep m
  for m in "${_vm_order[@]:-}"; do [ "$m" = "$rel" ] && return; done
  for dep in $(grep "^$rel:" "$vm_mods/modules.dep" | cut -d: -f2); do _vm_add_module "$dep"; done
  _vm_order+=("$rel")
}

vm_add_binaries() {
  local root="$1" b lib
  shift
  for b in "$@"; do
    mkdir -p "$root$(dirname "$b")"
    strip -g -o "$root$b" "$b" 2>/dev/null || cp "$b" "$root$b"
  done
  for lib in $(shared_libraries "$@"); do
    [ -e "$root$lib" ] && continue
    mkdir -p "$root$(dirname "$lib")"
    cp -L "$lib" "$root$lib"
  done
}

vm_init_header() {
  cat <<'INIT'
#!/bin/busybox sh
/bin/busybox --install -s /bin
export PATH=/bin:/usr/bin:/usr/sbin HOME=/tmp TMPDIR=/tmp
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
mkdir -p /dev/shm; mount -t tmpfs shm /dev/shm; mount -t tmpfs tmp /tmp
for m in $(cat /modules/order); do insmod /modules/$m || echo "DSAA-VM insmod $m failed"; done
ip link set lo up
INIT
}

vm_pack() {
  (cd "$1" && find . | cpio -o -H newc --quiet) > "$2"
}

vm_qemu() {
  vm_qemu=(qemu-system-x86_64 -accel tcg,thread=multi -cpu max -smp "$2" -m "$3" -display none -no-reboot -nodefaults
           -serial stdio -kernel "/boot/vmlinuz-$vm_kver" -initrd "$1"
           -append "console=ttyS0 quiet panic=-1 rdinit=/init${4:+ $4}")
}
