#!/usr/bin/env bash
# The robot graph (config/graphs/robot.yaml) and the base station (base_station.yaml) on
# two hosts: two network namespaces joined by a veth pair (addresses only inside them,
# multicast routed over the veth, LCM ttl=1), the real motor bridge driving emulated CiA 402
# drives over a local bus in the robot's namespace. robot_graph_test.py drives, kills and
# judges. Needs root.
# Usage: test/launcher/robot_graph_test.sh [BUILD_DIR]   (OCC_KEEP_TMP=1 keeps the run's files)
set -uo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/default}
tmp=$(mktemp -d)
base=occ-rbase-$$ robot=occ-rrobot-$$
cleanup() {
  for ns in "$base" "$robot"; do
    ip netns pids "$ns" 2>/dev/null | xargs -r kill -9 2>/dev/null
    ip netns del "$ns" 2>/dev/null
  done
  if [ -n "${OCC_KEEP_TMP:-}" ]; then echo "kept $tmp"; else rm -rf "$tmp"; fi
}
trap cleanup EXIT
set -e
ip netns add "$base"
ip netns add "$robot"
ip link add "wb$$" type veth peer name "wr$$"
ip link set "wb$$" netns "$base"
ip link set "wr$$" netns "$robot"
ip -n "$base" link set lo up
ip -n "$robot" link set lo up
ip -n "$base" addr add 192.168.78.1/24 dev "wb$$"
ip -n "$robot" addr add 192.168.78.2/24 dev "wr$$"
ip -n "$base" link set "wb$$" up multicast on
ip -n "$robot" link set "wr$$" up multicast on
ip -n "$base" route add 224.0.0.0/4 dev "wb$$"
ip -n "$robot" route add 224.0.0.0/4 dev "wr$$"
set +e
.venv/bin/python test/launcher/robot_graph_test.py "$build" "$tmp" "$base" "$robot" "occ-test-$$"
rc=$?
if [ $rc -ne 0 ]; then
  for f in robot.out base1.out base2.out; do
    echo "--- $f (tail) ---"
    tail -n 40 "$tmp/$f" 2>/dev/null
  done
  echo "--- emulator (non-EVENT lines) ---"
  grep -v '^EVENT' "$tmp/emu.log" | tail -n 20
  for f in "$tmp"/robot/*.log; do
    echo "--- $(basename "$f") (tail) ---"
    tail -n 15 "$f"
  done
fi
exit $rc
