#!/usr/bin/env bash
# Check of ./occ replay: test/netns_run.sh tools/replay_check.sh BUILD LCM_BIN. Not in
# ctest: a replay through lcm-logplayer has no back-pressure, and in a fresh CI-like run
# one drivetrain command differed after 2790 identical ticks (see the launcher issue).
# Records a run of the simulator graph (feedforward + feedback active over a concave
# 135° edge), replays its inputs into a fresh graph of the control nodes with the real
# lcm-logplayer, and requires every control output to be identical tick by tick.
set -uo pipefail
cd "$(dirname "$0")/.."
build=$1 lcm_bin=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$build/bin/occ_launch" config/graphs/sim.yaml --run-dir "$tmp/run" --status-interval-s 0 \
  --set TRACK=sim/tracks/concave_135.yaml --set MISSION=config/missions/reference_track.yaml \
  --set DURATION_S=20 > "$tmp/launch.out" 2>&1 || { cat "$tmp/launch.out"; exit 1; }
out=$(.venv/bin/python tools/replay.py "$tmp/run" --speed 0.1 --build "$build" --lcm-bin "$lcm_bin" 2>&1)
rc=$?
echo "$out"
[ $rc -eq 0 ] || { echo "FAIL replay differs (exit $rc)"; exit 1; }
echo "$out" | grep -q "identical: [0-9]* ticks" || { echo "FAIL no identical verdict"; exit 1; }
echo "ok: replay identical"
