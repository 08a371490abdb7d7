#!/bin/sh
# Boots Debian 12's own kernel in QEMU with SocketCAN (can-dev, vcan, can, can-raw; or
# the modules in $OCC_VM_MODULES) loaded and the host root shared read-only over virtio-9p, then runs one command
# inside the VM, chrooted into the host root, so build-tree binaries run unchanged.
#
#   vm_run.sh CACHE_DIR COMMAND [ARGS...]
#
# CACHE_DIR holds the downloaded kernel package and the unpacked tree (under build/).
# The exit code is the command's; 77 means "cannot run here" (ctest SKIP), with the
# reason on stderr: no QEMU, no busybox-static, no kernel package reachable.
set -eu

cache=$1
shift
here=$(cd "$(dirname "$0")" && pwd)

skip() { echo "SKIP: $*" >&2; exit 77; }

command -v qemu-system-x86_64 >/dev/null 2>&1 || skip "qemu-system-x86_64 not installed (qemu-system-x86)"
busybox=$(command -v busybox || true)
[ -n "$busybox" ] || skip "busybox not installed (busybox-static)"
if command -v readelf >/dev/null 2>&1 && readelf -l "$busybox" 2>/dev/null | grep -q INTERP; then
  skip "$busybox is dynamically linked: the initramfs needs busybox-static"
fi
command -v cpio >/dev/null 2>&1 || skip "cpio not installed"

kroot=$("$here/fetch_kernel.sh" "$cache") || exit $?
kver=$(ls "$kroot/lib/modules" | head -n1)
moddir=$kroot/lib/modules/$kver/kernel

# Initramfs: busybox, the modules in dependency order, and an init that mounts the
# host root and runs the command. Built fresh per run in a private temp dir.
work=$(mktemp -d "${TMPDIR:-/tmp}/occ-vm.XXXXXX")
trap 'rm -rf "$work"' EXIT INT TERM
mkdir -p "$work/rd/bin" "$work/rd/mod" "$work/rd/host" "$work/rd/proc" "$work/rd/sys" "$work/rd/dev"
cp "$busybox" "$work/rd/bin/busybox"
# 9p for the host root, then the test's own modules in dependency order
# (OCC_VM_MODULES; default SocketCAN, test/teleop/gamepad_vm_test.sh passes evdev uinput).
mods="virtio_ring virtio virtio_pci_modern_dev virtio_pci_legacy_dev virtio_pci netfs fscache
      9pnet 9pnet_virtio 9p ${OCC_VM_MODULES:-can-dev vcan can can-raw}"
i=0
for m in $mods; do
  f=$(find "$moddir" -name "$m.ko" -o -name "$m.ko.xz" -o -name "$m.ko.zst" | head -n1)
  [ -n "$f" ] || { echo "module $m missing in $kroot" >&2; exit 1; }
  i=$((i + 1))
  case $f in
    *.xz) xz -dc "$f" >"$work/rd/mod/$(printf %02d $i)-$m.ko" ;;
    *.zst) zstd -qdc "$f" >"$work/rd/mod/$(printf %02d $i)-$m.ko" ;;
    *) cp "$f" "$work/rd/mod/$(printf %02d $i)-$m.ko" ;;
  esac
done
# The checkout, if it lives under /tmp (the VM mounts a fresh tmpfs there).
checkout=$(cd "$(dirname "$0")/../.." && pwd -P)
case "$checkout" in /tmp/*) printf '%s' "$checkout" >"$work/rd/keep" ;; *) : >"$work/rd/keep" ;; esac
# The command line is passed as a file so that any quoting survives.
: >"$work/rd/cmd"
for a in "$@"; do printf '%s\n' "$a" >>"$work/rd/cmd"; done
cat >"$work/rd/init" <<'INIT'
#!/bin/busybox sh
/bin/busybox mount -t proc proc /proc
/bin/busybox mount -t sysfs sys /sys
/bin/busybox mount -t devtmpfs dev /dev
for m in /mod/*.ko; do /bin/busybox insmod "$m" || echo "OCC_VM: insmod $m failed"; done
/bin/busybox mount -t 9p -o trans=virtio,version=9p2000.L,ro,msize=262144 hostroot /host ||
  echo "OCC_VM: 9p mount failed"
/bin/busybox mount -t proc proc /host/proc
/bin/busybox mount -t sysfs sys /host/sys
/bin/busybox mount -t devtmpfs dev /host/dev
# A fresh tmpfs on /tmp, but a checkout that lives under the host's /tmp (CI clones
# may) stays visible at its own path: bind it back from the host's /tmp.
/bin/busybox mkdir -p /oldtmp
/bin/busybox mount -o bind /host/tmp /oldtmp
/bin/busybox mount -t tmpfs tmp /host/tmp
if [ -s /keep ]; then
  keep=$(/bin/busybox cat /keep)
  /bin/busybox mkdir -p "/host$keep"
  /bin/busybox mount -o bind "/oldtmp${keep#/tmp}" "/host$keep"
fi
/bin/busybox mount -t tmpfs run /host/run
set --
while IFS= read -r line; do set -- "$@" "$line"; done </cmd
/bin/busybox chroot /host /usr/bin/env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME=/tmp TMPDIR=/tmp "$@"
echo "OCC_VM_RC=$?"
/bin/busybox poweroff -f
INIT
chmod +x "$work/rd/init"
(cd "$work/rd" && find . | cpio -o -H newc --quiet) >"$work/initrd"

kernel=${OCC_VM_KERNEL:-$kroot/boot/vmlinuz-$kver}
# The guest's timing is what the tests measure: give the emulator thread priority over
# builds sharing the host where we may (root); otherwise run at normal priority.
nice_cmd=""
if nice -n -10 true 2>/dev/null; then nice_cmd="nice -n -10"; fi
timeout "${OCC_VM_TIMEOUT:-120}" $nice_cmd qemu-system-x86_64 -M pc -accel tcg -m 512 -smp "${OCC_VM_SMP:-1}" \
  -nographic -no-reboot -kernel "$kernel" -initrd "$work/initrd" \
  -append "console=ttyS0 panic=-1 quiet loglevel=3 mitigations=off ${OCC_VM_APPEND:-}" \
  -virtfs local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap \
  -nic none </dev/null >"$work/console" 2>&1 || true
# Console without the carriage returns; the command's own output goes to stdout.
tr -d '\r' <"$work/console" | grep -v '^OCC_VM_RC=' || true
rc=$(tr -d '\r' <"$work/console" | sed -n 's/^OCC_VM_RC=\([0-9]*\)$/\1/p' | tail -n1)
[ -n "$rc" ] || { echo "VM did not report an exit code (boot failure or timeout)" >&2; exit 1; }
exit "$rc"
