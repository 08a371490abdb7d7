#!/bin/sh
# Runs inside the VM (chrooted into the host root, see vm_run.sh): vcan0 up, LCM on lo,
# then occ_can_emulator + occ_motor_bridge on vcan0 and the scenario probe; last, the
# cascade stage: occ_teleop (test/qemu/vm_mission.yaml, wall clock) -> occ_planar_control
# -> occ_drivetrain -> the bridge and the emulator (first-order plant), with the probe
# only observing (vm_cascade.h).
#   bridge_in_vm.sh REPO_ROOT BIN_DIR PROBE "PLANTS" [RATES] [CASCADE_RATES]
# PLANTS: emulator plants to run the scenario with, in one boot ("first-order physics").
# RATES (default "500"): CAN cycle rates to try in order. The probe skips (77) when
# the VM cannot hold a rate (TCG on a loaded host); the next, slower one is tried.
# CASCADE_RATES (default "125"): the same for the cascade stage. Its five LCM processes each
# receive every message (four per tick), which a TCG VM on this class of host cannot carry
# at 500 Hz, nor reliably at 250 Hz; faster hosts may pass "500 250 125".
set -u
repo=$1 bin=$2 probe=$3 plants=$4 rates=${5:-500} cascade_rates=${6:-125}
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

# Exit: the first failure's code; 77 (skip) only if every plant and the cascade skipped.
final=77
for plant in $plants; do
rc=77
# A TCG stall of the VM longer than the drives' consumer heartbeat (30 ms; up to 0.7 s on a
# 2-core host) faults every drive, and the bridge resets each fault: over the scenario's
# stages that exceeds the 3 resets a minute of config/motor_bridge.yaml, which would leave
# drives faulted and end the scenario early. The scenario's bridge gets the largest budget, 60;
# the limit itself is tested in motor_bridge_test (FaultResetsAreLimitedPerMinute...).
sed 's/^fault_resets_per_minute: .*/fault_resets_per_minute: 60/' config/motor_bridge.yaml \
  >/tmp/motor_bridge.yaml
for rate in $rates; do
  echo "=== CAN cycle $rate Hz, plant $plant ==="
  rm -f /tmp/emu.ctl && mkfifo /tmp/emu.ctl
  rt 40 "$bin/occ_can_emulator" --interface vcan0 --control /tmp/emu.ctl --plant "$plant" --lock-memory \
    >/tmp/emu.log 2>&1 &
  emu=$!
  rt 50 "$bin/occ_motor_bridge" --config /tmp/motor_bridge.yaml --interface vcan0 --virtual-bus \
    --rate-hz "$rate" --lock-memory >/tmp/bridge.log 2>&1 &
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
  echo "--- bridge log (tail, without statusword lines) ---"
  grep -v 'statusword' /tmp/bridge.log | tail -n 25
  echo "--- emulator: $(grep -c EVENT /tmp/emu.log) events; other lines:"
  grep -v '^EVENT' /tmp/emu.log | head -n 10
  [ "$rc" -eq 77 ] || break
done
if [ "$rc" -ne 77 ] && [ "$final" -eq 77 -o "$final" -eq 0 ]; then final=$rc; fi
done

# The cascade stage: the real nodes drive the real bridge; the probe observes. Node flags
# as in config/graphs/sim.yaml without feedforward and feedback (the drivetrain takes
# planar control's plan); the mission on the wall clock, as a realtime source is.
# Everything that reads LCM is started before the bridge (the clock) and the emulator, so
# that nothing is loaded while the ticks run: a page read over 9p then stalls the TCG VM
# (QEMU serves 9p beside the vCPU) long enough for the drives' heartbeat consumers to
# fault. For the same reason the observer keeps the nodes' binaries and libraries resident
# (--resident; the bridge and the emulator lock their own). occ_teleop, started too, blocks
# on opening its mission file, a FIFO that gets the mission once the observer says ready
# (its wall clock starts then).
cpu_s() { awk '{printf "%.1f", ($14 + $15) / 100}' "/proc/$1/stat" 2>/dev/null; }  # utime+stime
since() { awk -v a="$1" '{printf "%.1f", $1 - a}' /proc/uptime; }
mission=test/qemu/vm_mission.yaml
mission_text=$(cat "$mission")
# Planar control stops a teleop that went quiet (teleop_timeout_s, 0.5 s after its last
# command) by disabling the drives; the observer records until 0.3 s after occ_teleop has
# exited, which a crawling VM stretches past that point. The stage's planar control gets a
# 2 s timeout (the VM's /tmp is a tmpfs), so the drives are judged while they are commanded.
sed 's/^teleop_timeout_s: .*/teleop_timeout_s: 2.0/' config/planar_control.yaml \
  >/tmp/planar_control.yaml
set --  # the observer's --resident list: the nodes' binaries and their libraries
for node in occ_teleop occ_planar_control occ_drivetrain; do
  set -- "$@" --resident "$bin/$node"
  for lib in $(ldd "$bin/$node" | awk '$3 ~ /^\// {print $3}'); do set -- "$@" --resident "$lib"; done
done
# The VM is killed after OCC_VM_TIMEOUT (vm_run.sh: 120 s by default). An attempt takes
# about 10 s where the VM holds the cycle, but 30 s and more where it crawls: the observer
# skips once the VM's uptime reaches 105 s, and no attempt begins with less than 30 s left.
rc=77
for rate in $cascade_rates; do
  echo "=== Cascade: mission -> planar control -> drivetrain -> bridge at $rate Hz, plant first-order ==="
  left=$((105 - $(cut -d. -f1 /proc/uptime)))
  if [ "$left" -lt 30 ]; then
    echo "SKIP: the VM has $left s left: no time for the cascade stage (TCG on a loaded host)"
    rc=77
    break
  fi
  t_stage=$(cut -d' ' -f1 /proc/uptime)
  rm -f /tmp/mission.done /tmp/cascade.fifo /tmp/mission.fifo /tmp/teleop.pid
  mkfifo /tmp/cascade.fifo /tmp/mission.fifo
  # The observer writes "ready" to the FIFO once the drives are up and the cycle holds; its
  # wrapper writes "exited" when it has ended. The script blocks on it (no polling).
  exec 3<>/tmp/cascade.fifo
  ( (rt 20 "$probe" --cascade-mission "$mission" --robot config/robot.yaml \
      --ready-file /tmp/cascade.fifo --done-file /tmp/mission.done \
      --drivetrain-log /tmp/drivetrain.log --rate-hz "$rate" --time-limit-s "$left" "$@" \
      >/tmp/probe.log 2>&1)
    code=$?; echo exited >&3; exit $code ) &
  observer=$!
  # occ_teleop's exit code goes to the done file, which ends the observer's wait.
  ( (rt 33 "$bin/occ_teleop" --source mission --mission /tmp/mission.fifo --clock wall \
      --config config/teleop.yaml >/tmp/teleop.log 2>&1) &
    echo $! >/tmp/teleop.pid; wait $!; echo $? >/tmp/mission.done ) &
  rt 34 "$bin/occ_planar_control" --robot config/robot.yaml --config /tmp/planar_control.yaml \
    >/tmp/planar.log 2>&1 &
  planar=$!
  rt 35 "$bin/occ_drivetrain" --robot config/robot.yaml --config config/drivetrain.yaml \
    --setpoint-channel OCC_WHEEL_PLAN >/tmp/drivetrain.log 2>&1 &
  drivetrain=$!
  rt 40 "$bin/occ_can_emulator" --interface vcan0 --plant first-order --lock-memory \
    >/tmp/emu.log 2>&1 &
  emu=$!
  rt 50 "$bin/occ_motor_bridge" --interface vcan0 --virtual-bus --rate-hz "$rate" --lock-memory \
    >/tmp/bridge.log 2>&1 &
  bridge=$!
  read -r line <&3
  t_ready=$(since "$t_stage")
  # Opened read-write, which does not block: a teleop that is gone cannot hang the script.
  # Without "ready" the teleop reads an empty mission and exits.
  exec 6<>/tmp/mission.fifo
  if [ "$line" = ready ]; then printf '%s\n' "$mission_text" >&6; fi
  exec 6<&-
  wait "$observer"
  rc=$?
  exec 3<&-
  cat /tmp/probe.log
  echo "--- stage $(since "$t_stage") s, observer ready at $t_ready s; CPU s: emulator" \
    "$(cpu_s $emu), bridge $(cpu_s $bridge), drivetrain $(cpu_s $drivetrain), planar control" \
    "$(cpu_s $planar) ---"
  read -r teleop </tmp/teleop.pid
  kill "$teleop" "$emu" "$bridge" "$drivetrain" "$planar" 2>/dev/null
  wait 2>/dev/null
  for log in teleop planar drivetrain; do
    echo "--- $log log (head) ---"
    head -n 12 /tmp/$log.log 2>/dev/null
  done
  [ "$rc" -eq 77 ] || break
done
if [ "$rc" -ne 77 ] && [ "$final" -eq 77 -o "$final" -eq 0 ]; then final=$rc; fi
rc=$final
[ "$startup_fail" -eq 0 ] || rc=1
exit $rc
