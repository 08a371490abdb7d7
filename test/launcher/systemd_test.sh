#!/usr/bin/env bash
# Emits systemd units for every host of every shipped graph; systemd-analyze verify
# must accept them. The robot's units: the graph's restart limit (StartLimitIntervalSec,
# StartLimitBurst), Restart=on-failure, User=, SCHED_FIFO for the motor bridge, a recorder.
set -uo pipefail
launch=$1 graphs=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
command -v systemd-analyze >/dev/null || { echo "systemd-analyze not installed"; exit 1; }
status=0
for g in "$graphs"/*.yaml; do
  for host in $(grep -oE 'host: *[A-Za-z0-9_-]+' "$g" | awk '{print $2}' | sort -u); do
    "$launch" "$g" --host "$host" --emit-systemd "$tmp/$(basename "$g" .yaml)-$host" >/dev/null || status=1
  done
done
units=$(ls "$tmp"/*/*.service 2>/dev/null)
[ -n "$units" ] || { echo "FAIL no units written"; exit 1; }
for dir in "$tmp"/*/; do
  # All units of a host together, so their After=/Wants= chain resolves.
  if out=$(cd "$dir" && systemd-analyze verify ./*.service 2>&1) && [ -z "$out" ]; then
    echo "ok   $(ls "$dir" | tr '\n' ' ')"
  else
    echo "FAIL $dir: $out"; status=1
  fi
done
bridge=$tmp/robot-robot/occ-robot-motor_bridge.service
for want in "StartLimitIntervalSec=60" "StartLimitBurst=6" "Restart=on-failure" "User=" \
    "CPUSchedulingPolicy=fifo" "CPUSchedulingPriority=80" "StateDirectory=occ/robot"; do
  if grep -q "^$want" "$bridge"; then echo "ok   $want in $(basename "$bridge")"
  else echo "FAIL $want missing in $bridge"; status=1; fi
done
recorder=$tmp/robot-robot/occ-robot-recorder.service
if grep -q '^ExecStart=.*lcm-logger -q -s .*/var/lib/occ/robot/run-%%Y%%m%%d' "$recorder"; then
  echo "ok   recorder unit: lcm-logger into /var/lib/occ/robot, one file per start"
else
  echo "FAIL recorder unit: $(grep ExecStart "$recorder" 2>&1)"; status=1
fi
exit $status
