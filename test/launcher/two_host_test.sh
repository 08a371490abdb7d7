#!/usr/bin/env bash
# Two hosts on one LAN: two network namespaces joined by a veth pair (addresses only
# inside them, multicast routed over the veth, LCM ttl=1). The base station runs teleop
# and planar control, the robot host the simulator, drivetrain, feedforward and feedback
# (config/graphs/sim.yaml, split with --host). Prints the run's §8 measures beside those
# of the same run on one host, and exits 0 if the motor commands of both runs are equal
# tick by tick (test/compare_motor_cmds.py). Needs root.
# Usage: test/launcher/two_host_test.sh [BUILD_DIR]
set -uo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/default}
tmp=$(mktemp -d)
base=occ-base-$$ robot=occ-robot-$$
cleanup() {
  for ns in "$base" "$robot"; do
    ip netns pids "$ns" 2>/dev/null | xargs -r kill -9 2>/dev/null
    ip netns del "$ns" 2>/dev/null
  done
  rm -rf "$tmp"
}
trap cleanup EXIT
set -e
ip netns add "$base"
ip netns add "$robot"
ip link add "vb$$" type veth peer name "vr$$"
ip link set "vb$$" netns "$base"
ip link set "vr$$" netns "$robot"
ip -n "$base" link set lo up
ip -n "$robot" link set lo up
ip -n "$base" addr add 192.168.77.1/24 dev "vb$$"
ip -n "$robot" addr add 192.168.77.2/24 dev "vr$$"
ip -n "$base" link set "vb$$" up multicast on
ip -n "$robot" link set "vr$$" up multicast on
ip -n "$base" route add 224.0.0.0/4 dev "vb$$"
ip -n "$robot" route add 224.0.0.0/4 dev "vr$$"
set +e
track=sim/tracks/concave_135.yaml
common=(config/graphs/sim.yaml --status-interval-s 0 --lcm-url "udpm://239.255.76.67:7667?ttl=1"
        --set TRACK=$track --no-isolation --allow-shared-network)
# These two namespaces are the check's own LAN: the launcher is told so explicitly.
ip netns exec "$base" "$build/bin/occ_launch" "${common[@]}" --host base --no-record \
  --run-dir "$tmp/base" > "$tmp/base.out" 2>&1 &
base_pid=$!
for _ in $(seq 50); do grep -q "teleop: ready" "$tmp/base.out" 2>/dev/null && break; sleep 0.1; done
ip netns exec "$robot" "$build/bin/occ_launch" "${common[@]}" --host robot \
  --run-dir "$tmp/robot" > "$tmp/robot.out" 2>&1
robot_rc=$?
kill -TERM $base_pid
wait $base_pid
test/netns_run.sh "$build/bin/occ_launch" config/graphs/sim.yaml --status-interval-s 0 \
  --set TRACK=$track --run-dir "$tmp/single" > "$tmp/single.out" 2>&1
single_rc=$?
if [ $robot_rc -ne 0 ] || [ $single_rc -ne 0 ]; then
  echo "FAIL: robot host exit $robot_rc, single host exit $single_rc"
  cat "$tmp/base.out" "$tmp/robot.out" "$tmp/single.out"
  exit 1
fi
for run in robot single; do
  "$build/bin/occ_measure" --log "$tmp/$run/run.lcmlog" --track $track --out "$tmp/$run.json" || exit 1
done
# The measures of both runs, for the record: they come from the recordings, and the
# recorder may drop a message under load (a dropped peak sample changes the peak).
python3 - "$tmp/robot.json" "$tmp/single.json" <<'PY'
import json, sys
keys = ("peak_torque_nm", "abs_peak_torque_nm", "fight_torque_nm")
for name, f in (("two hosts", sys.argv[1]), ("one host", sys.argv[2])):
    d = json.load(open(f))
    e = d["edges"][0]
    print(f"{name:9s}: {d['ticks']} ticks recorded, distance {1e3 * d['distance_m']:.4f} mm, "
          + ", ".join(f"{k} {e.get(k, float('nan')):.6f}" for k in keys))
PY
# The check: the motor commands are the same on every tick both recordings hold (the
# launcher's control.lcmlog, whose recorder keeps up under load: src/tools/record_main.cc).
.venv/bin/python test/compare_motor_cmds.py "$build" "$tmp/robot/control.lcmlog" \
  "$tmp/single/control.lcmlog"
rc=$?
if [ $rc -ne 0 ]; then
  # Lockstep is deterministic only while no wall-clock deadline expires: say which did.
  grep -H "no teleop command\|lockstep timeout\|HOLD at\|dropped" "$tmp"/{base,robot,single}/*.log
fi
exit $rc
