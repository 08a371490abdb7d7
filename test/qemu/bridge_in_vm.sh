#!/bin/sh
# Runs inside the VM (chrooted into the host root, see vm_run.sh): vcan0 up, LCM on lo,
# then occ_can_emulator + occ_motor_bridge on vcan0 and the scenario probe.
#   bridge_in_vm.sh REPO_ROOT BIN_DIR PROBE "PLANTS" [RATES]
# PLANTS: emulator plants to run the scenario with, in one boot ("first-order physics").
# RATES (default "500"): CAN cycle rates to try in order. The probe skips (77) when
# the VM cannot hold a rate (TCG on a loaded host); the next, slower one is tried.
set -u
repo=$1 bin=$2 probe=$3 plants=$4 rates=${5:-500}
ip link add dev vcan0 type vcan && ip link set vcan0 up || { echo "vcan0 setup failed"; exit 2; }
ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo ||
  { echo "lo multicast setup failed"; exit 2; }
cd "$repo" || exit 2
# Real-time priorities as on the robot: bridge above the drives above the cascade.
# rt replaces its (sub)shell, so that $! of "rt ... &" is the program's own pid.
rt() { prio=$1; shift; if chrt -f "$prio" true 2>/dev/null; then exec chrt -f "$prio" "$@"; fi; exec "$@"; }
# Deterministic start-up checks on the real interface (no timing involved).
startup_fail=0
out=$(timeout 20 "$bin/occ_motor_bridge" --interface vcan0 2>&1); code=$?
if [ "$code" -eq 1 ] && echo "$out" | grep -q 'can_set_bitrate(vcan0, 1000000) failed'; then
  echo "ASSERT startup.vcan_needs_virtual_bus       PASS: libsocketcan refused the bitrate on vcan: exit 1"
else
  echo "ASSERT startup.vcan_needs_virtual_bus       FAIL: exit $code: $out"; startup_fail=1
fi
out=$(timeout 20 "$bin/occ_motor_bridge" --interface vcan0 --virtual-bus --rate-hz 1000 2>&1); code=$?
if [ "$code" -eq 3 ] && echo "$out" | grep -q 'refusing to start'; then
  echo "ASSERT startup.refuses_1khz_bus_overload    PASS: exit 3, $(echo "$out" | grep 'total at')"
else
  echo "ASSERT startup.refuses_1khz_bus_overload    FAIL: exit $code: $out"; startup_fail=1
fi
if ip link show vcan0 | grep -q '<.*UP.*>'; then
  echo "ASSERT startup.interface_left_up            PASS: vcan0 is up after the refused configuration"
else
  echo "ASSERT startup.interface_left_up            FAIL: vcan0 left down"; startup_fail=1
  ip link set vcan0 up
fi

# Exit: the first failure's code; 77 (skip) only if every plant skipped.
final=77
for plant in $plants; do
rc=77
for rate in $rates; do
  echo "=== CAN cycle $rate Hz, plant $plant ==="
  rm -f /tmp/emu.ctl && mkfifo /tmp/emu.ctl
  rt 40 "$bin/occ_can_emulator" --interface vcan0 --control /tmp/emu.ctl --plant "$plant" --lock-memory \
    >/tmp/emu.log 2>&1 &
  emu=$!
  rt 50 "$bin/occ_motor_bridge" --interface vcan0 --virtual-bus --rate-hz "$rate" --lock-memory \
    >/tmp/bridge.log 2>&1 &
  bridge=$!
  # The probe's report goes to a file: the VM's serial console is slow enough under TCG
  # to stall whoever writes to it.
  (rt 30 "$probe" --fifo /tmp/emu.ctl --events /tmp/emu.log --bridge-pid "$bridge" \
    --bridge-log /tmp/bridge.log --plant "$plant" --rate-hz "$rate" >/tmp/probe.log 2>&1)
  rc=$?
  cat /tmp/probe.log
  kill "$emu" "$bridge" 2>/dev/null
  wait 2>/dev/null
  echo "--- bridge log (head) ---"
  head -n 30 /tmp/bridge.log
  echo "--- emulator: $(grep -c EVENT /tmp/emu.log) events; other lines:"
  grep -v '^EVENT' /tmp/emu.log | head -n 10
  [ "$rc" -eq 77 ] || break
done
if [ "$rc" -ne 77 ] && [ "$final" -eq 77 -o "$final" -eq 0 ]; then final=$rc; fi
done
rc=$final
[ "$startup_fail" -eq 0 ] || rc=1
exit $rc
