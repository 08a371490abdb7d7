#!/bin/sh
# Boots Debian 12's own kernel in QEMU with evdev and uinput loaded (this machine's kernel
# has no uinput; docs/DESIGN.md §5), shares the host root read-only over virtio-9p and runs
# CHECK (teleop_uinput_pad_check) inside, chrooted into the host root: the VM recipe of
# test/qemu/vm_run.sh with other modules.
#
#   gamepad_vm_test.sh CACHE_DIR CHECK
#
# Exit 77 = cannot run here (ctest SKIP), reason on stderr.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
OCC_VM_MODULES="evdev uinput" OCC_VM_TIMEOUT=${OCC_VM_TIMEOUT:-240} \
  exec "$here/../qemu/vm_run.sh" "$1" "$(readlink -f "$2")"
