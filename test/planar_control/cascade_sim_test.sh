#!/usr/bin/env bash
# Closed-loop cascade in simulation: occ_sim (lockstep) + occ_drivetrain + occ_planar_control
# + occ_teleop (mission on the tick clock), recorded by cascade_probe, checked by
# check_cascade.py. Must run inside test/netns_run.sh (udpm on a private lo only).
# Usage: cascade_sim_test.sh SCENARIO BIN_DIR PROBE
#   mission       straight_turn_stop.yaml: distance within 1 %, heading within 5 %, at rest
#   speed_output  t31_no1_speed_output.yaml (thesis Table 3.1 No.1): v_x agrees with v_f, v_b
#   teleop_dies   teleop killed mid-run: plan zero within the stale timeout, time to rest
#   planar_dies   planar control killed mid-run: drivetrain holds within 20 ms + one tick
set -euo pipefail
scenario=$1 bin=$2 probe=$3
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
cd "$root"
url="udpm://239.255.76.67:7667?ttl=0"
out=$(mktemp -d /tmp/occ_cascade_${scenario}.XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT

start() {  # NAME CMD...: background process logging to $out/NAME.log
  local name=$1; shift
  "$@" >"$out/$name.log" 2>&1 &
  pids+=($!)
  eval "pid_$name=$!"
}

case "$scenario" in
  mission)
    mission=config/missions/straight_turn_stop.yaml
    duration=25.0 ;;  # the mission lasts 15 + 7.85 + 2 s
  speed_output)
    mission=config/missions/t31_no1_speed_output.yaml
    duration=21.0 ;;
  teleop_dies|planar_dies)
    mission=$out/long_straight.yaml
    printf 'segments:\n  - {linear_speed_m_s: 0.02, duration_s: 60}\n  - {duration_s: 1}\n' \
      >"$mission"
    # The lockstep run goes ~6x faster than real time and the kill below polls the probe's
    # recording: on a busy machine it lands seconds of sim time after 1.5 s, so the run
    # leaves room for what each check judges after a late kill (the stop, the hold).
    duration=10.0 ;;
  *) echo "unknown scenario $scenario" >&2; exit 2 ;;
esac

start probe "$probe" --lcm-url "$url" --out "$out"
start drivetrain "$bin/occ_drivetrain" --lcm-url "$url" --setpoint-channel OCC_WHEEL_PLAN
start planar "$bin/occ_planar_control" --lcm-url "$url"
start teleop "$bin/occ_teleop" --lcm-url "$url" --source mission --mission "$mission"
sleep 1.0
# A short lockstep timeout: when a node is killed the simulator keeps ticking (with the
# last command, counted) so the drivetrain's tick-clock hold can show.
"$bin/occ_sim" --lcm-url "$url" --track "$here/flat_plate.yaml" --mode lockstep \
  --rate-hz 500 --seed 1 --duration-s "$duration" --lockstep-timeout-ms 50 \
  >"$out/sim.log" 2>&1 &
sim=$!
pids+=($sim)

kill_at_sim_time() {  # NAME SECONDS: kill NAME once the probe has seen that much sim time
  local name=$1 t=$2
  for _ in $(seq 1 600); do
    local last
    last=$(tail -n 1 "$out/truth.csv" 2>/dev/null | cut -d, -f1)
    local first
    first=$(sed -n 2p "$out/truth.csv" 2>/dev/null | cut -d, -f1)
    if [ -n "$last" ] && [ -n "$first" ] && [ "$last" != utime ] &&
       [ $((last - first)) -ge "$(awk -v t="$t" 'BEGIN { printf "%d", t * 1e6 }')" ]; then
      local var="pid_$name"
      kill -9 "${!var}"
      echo "killed $name at sim time >= $t s"
      return 0
    fi
    sleep 0.05
  done
  echo "sim time never reached $t s" >&2
  return 1
}

case "$scenario" in
  teleop_dies) kill_at_sim_time teleop 1.5 ;;
  planar_dies) kill_at_sim_time planar 1.5 ;;
esac

if ! wait "$sim"; then
  echo "occ_sim failed:" >&2
  tail -20 "$out/sim.log" >&2
  exit 1
fi
sleep 0.3
kill -INT "$pid_probe" 2>/dev/null || true
sleep 0.3
for f in sim drivetrain planar teleop; do
  echo "--- $f.log (tail)"
  tail -n 4 "$out/$f.log"
done
"${PYTHON:-python3}" "$here/check_cascade.py" "$scenario" "$out"
rm -rf "$out"
