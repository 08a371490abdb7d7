#!/usr/bin/env bash
# ./occ bringup --sign-check against the emulated drives: occ_can_emulator (four CiA 402
# drives) and the real occ_motor_bridge on a local bus, in a private network namespace
# (run through test/netns_run.sh). Checked: the operator's yes for all four wheels passes
# with every encoder turning the commanded way by at least half the travel; a "no" for FR
# fails naming motor_sign[1] and the fix; a second commander (the drivetrain) and an
# engaged e-stop are refused before anything turns (exit 2).
# Usage: bringup_sign_check_test.sh BUILD_DIR
set -uo pipefail
cd "$(dirname "$0")/../.."
bin=$1/bin
tmp=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
fail=0
check() {  # NAME OK DETAIL
  if [ "$2" = 1 ]; then echo "ok: $1: $3"; else echo "FAIL: $1: $3"; fail=1; fi
}
bus=occ-bringup-$$
"$bin/occ_can_emulator" --interface "local:$bus" --timer-hz 1000 > "$tmp/emu.log" 2>&1 &
pids+=($!)
sleep 0.3
"$bin/occ_motor_bridge" --config config/motor_bridge.yaml --robot config/robot.yaml \
  --interface "local:$bus" > "$tmp/bridge.log" 2>&1 &
pids+=($!)
sleep 1.0

out=$("$bin/occ_bringup" --sign-check --answers yyyy --seconds 1 2>&1); rc=$?
echo "$out"
n_ok=$(echo "$out" | grep -c "encoder: .* -> ok")
check all_forward "$([ $rc -eq 0 ] && [ "$n_ok" -eq 4 ] && echo 1)" \
  "exit $rc, $n_ok of 4 encoders turned the commanded way"

out=$("$bin/occ_bringup" --sign-check --answers ynyy --seconds 1 2>&1); rc=$?
check fr_backwards "$([ $rc -eq 1 ] && echo "$out" | grep -q 'motor_sign\[1\] in config/robot.yaml should be +1' && echo 1)" \
  "exit $rc: $(echo "$out" | grep 'FAIL:' | head -1)"

"$bin/occ_drivetrain" --robot config/robot.yaml --config config/drivetrain.yaml \
  > "$tmp/drivetrain.log" 2>&1 &
dt=$!
sleep 0.5
out=$("$bin/occ_bringup" --sign-check --answers yyyy 2>&1); rc=$?
kill $dt; wait $dt 2>/dev/null
check second_commander "$([ $rc -eq 2 ] && echo "$out" | grep -q 'another node commands the drives' && echo 1)" \
  "exit $rc: $(echo "$out" | tail -1)"

"$bin/occ_estop" --source test > /dev/null 2>&1
out=$("$bin/occ_bringup" --sign-check --answers yyyy 2>&1); rc=$?
"$bin/occ_estop" --source test --release > /dev/null 2>&1
check estop_refused "$([ $rc -eq 2 ] && echo "$out" | grep -q 'e-stop holds the drives' && echo 1)" \
  "exit $rc: $(echo "$out" | tail -1)"

out=$(echo | "$bin/occ_bringup" --sign-check 2>&1); rc=$?
check needs_operator "$([ $rc -eq 2 ] && echo "$out" | grep -q 'needs an operator' && echo 1)" \
  "exit $rc without a terminal or --answers"
[ $fail -eq 0 ] || { echo "--- bridge log (tail)"; tail -20 "$tmp/bridge.log"; }
exit $fail
