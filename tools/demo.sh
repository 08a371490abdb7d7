#!/usr/bin/env bash
# ./occ demo: the reference track in the simulator, through the full multi-process
# graph in lockstep (config/graphs/sim.yaml, isolated network namespace), once per
# control mode; each run recorded; then the report and its summary table.
# Everything lands in out/demo/ (out/demo/summary.json, summary.md, per-run plots).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
build=${OCC_BUILD:-build/default}
out=out/demo
track=${OCC_DEMO_TRACK:-sim/tracks/reference.yaml}
bin=$build/bin

for needed in occ_launch occ_sim occ_drivetrain occ_planar_control occ_teleop occ_measure \
    occ_compose_run; do
  if [ ! -x "$bin/$needed" ]; then
    echo "[demo] cannot run: $bin/$needed is not built" >&2
    exit 3
  fi
done

# The control modes, one per line: name FF_ENABLED FF_MODE FB_ENABLED FB_MODE FB_INPUT
# DT_INPUT (config/graphs/sim.yaml's variables), from the one table in src/compose/modes.h.
modes=$("$bin/occ_compose_run" --list-modes)

elapsed() { awk -v now="$(date +%s.%N)" -v t0="$1" 'BEGIN { printf "%.1f", now - t0 }'; }

rm -rf "$out"
mkdir -p "$out"
runs=()
total=$(echo "$modes" | grep -c .)
i=0
start_all=$(date +%s.%N)
while read -r name ff ff_mode fb fb_mode fb_input dt_input; do
  [ -n "$name" ] || continue
  i=$((i + 1))
  missing=""
  [ "$ff" = true ] && [ ! -x "$bin/occ_feedforward" ] && missing="occ_feedforward"
  [ "$fb" = true ] && [ ! -x "$bin/occ_feedback" ] && missing="$missing occ_feedback"
  if [ -n "$missing" ]; then
    echo "[demo] $i/$total $name: skipped, not built yet:$missing"
    continue
  fi
  printf '[demo] %d/%d %-13s running ... ' "$i" "$total" "$name"
  t0=$(date +%s.%N)
  if "$bin/occ_launch" config/graphs/sim.yaml --run-dir "$out/$name" --status-interval-s 0 \
      --set TRACK="$track" --set FF_ENABLED="$ff" --set FF_MODE="$ff_mode" \
      --set FB_ENABLED="$fb" --set FB_MODE="$fb_mode" --set FB_INPUT="$fb_input" \
      --set DT_INPUT="$dt_input" > "$out/$name.launch.log" 2>&1; then
    printf 'done in %s s\n' "$(elapsed "$t0")"
    runs+=("$out/$name")
  else
    echo "FAILED (see $out/$name.launch.log and the node logs in $out/$name/)"
    tail -5 "$out/$name.launch.log" | sed 's/^/    /'
    exit 1
  fi
done <<< "$modes"

[ ${#runs[@]} -gt 0 ] || { echo "[demo] no mode could run" >&2; exit 1; }
echo "[demo] report"
.venv/bin/python tools/report.py --build "$build" --out "$out" "${runs[@]}"
echo "[demo] finished in $(elapsed "$start_all") s; everything is under $out/"
