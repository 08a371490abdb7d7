#!/usr/bin/env bash
# The composed stages (config/graphs/sim_composed.yaml, one occ_composed process) give the
# motor commands of the separate nodes (config/graphs/sim.yaml), tick by tick: both graphs
# run in lockstep on the same track, seed and duration, each in its own private network
# namespace (occ_launch), and their recorded OCC_MOTOR_CMD are compared by seq (from the
# launcher's control.lcmlog, whose recorder keeps up under load: src/tools/record_main.cc).
# Usage: test/compose/composed_equals_separate_test.sh BUILD_DIR [DURATION_S]
set -uo pipefail
cd "$(dirname "$0")/../.."
build=${1:?usage: $0 BUILD_DIR [DURATION_S]}
duration=${2:-20}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The concave 135° edge is announced and crossed within the first seconds.
common=(--status-interval-s 0 --set TRACK=sim/tracks/concave_135.yaml --set DURATION_S=$duration)
for graph in sim sim_composed; do
  if ! "$build/bin/occ_launch" config/graphs/$graph.yaml "${common[@]}" --run-dir "$tmp/$graph" \
      > "$tmp/$graph.out" 2>&1; then
    echo "FAIL: $graph graph"
    cat "$tmp/$graph.out"
    tail -n 5 "$tmp/$graph"/*.log
    exit 1
  fi
done
.venv/bin/python test/compare_motor_cmds.py "$build" "$tmp/sim/control.lcmlog" \
  "$tmp/sim_composed/control.lcmlog"
