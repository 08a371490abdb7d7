#!/usr/bin/env bash
# Check of ./occ replay, in ctest as replay_reproduces_recorded_run (label integration,
# test/tools/CMakeLists.txt):
#   test/netns_run.sh tools/replay_check.sh BUILD LCM_BIN [SPEED]
# Records a run of the simulator graph (feedforward + feedback active over a concave 135°
# edge), replays its inputs into a fresh graph of the control nodes with the real
# lcm-logplayer (no back-pressure: bursts after every stall), and requires every control
# output to be identical tick by tick.
# A replay needs every input of the run, and lcm-logger loses messages on a busy machine
# (its subscription queue holds 30 messages, three ticks of a lockstep run): the launcher
# also records the replay's channels with occ_record (control.lcmlog, a deep queue), which
# the replay plays and compares. If even that recording lost inputs, the run is recorded
# again, at most three times; when no recording is complete the replay cannot be judged and
# the check exits 77 (skipped).
set -uo pipefail
cd "$(dirname "$0")/.."
build=$1 lcm_bin=$2 speed=${3:-0.5}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
for attempt in 1 2 3; do
  rm -rf "$tmp/run"
  "$build/bin/occ_launch" config/graphs/sim.yaml --run-dir "$tmp/run" --status-interval-s 0 \
    --set TRACK=sim/tracks/concave_135.yaml --set MISSION=config/missions/reference_track.yaml \
    --set DURATION_S=20 > "$tmp/launch.out" 2>&1 || { cat "$tmp/launch.out"; exit 1; }
  [ -f "$tmp/run/control.lcmlog" ] || { echo "FAIL the launcher recorded no control.lcmlog"; exit 1; }
  out=$(.venv/bin/python tools/replay.py "$tmp/run" \
    --speed "$speed" --build "$build" --lcm-bin "$lcm_bin" 2>&1)
  rc=$?
  echo "$out"
  [ $rc -eq 3 ] || break
  echo "recording $attempt lost inputs: recording again"
done
[ $rc -ne 3 ] || { echo "SKIP no recording kept every input (machine too busy)"; exit 77; }
[ $rc -eq 0 ] || { echo "FAIL replay differs (exit $rc)"; exit 1; }
echo "$out" | grep -q "identical: [0-9]* ticks" || { echo "FAIL no identical verdict"; exit 1; }
echo "ok: replay identical"
