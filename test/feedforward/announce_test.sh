#!/usr/bin/env bash
# ./occ announce against a running occ_feedforward (inside test/netns_run.sh): a valid
# announcement is published, taken (the feedforward's status reports the crossing) and the
# tool says so (exit 0); one the feedforward would refuse is refused before it is sent,
# with the feedforward's reason (exit 2), and the feedforward stays idle. The seq the tool
# prints then names the crossing for a correction and a cancel (taken, exit 0); a cancel
# of another seq is refused by the feedforward, which names the active one (exit 1).
# Usage: announce_test.sh BUILD_DIR PYTHON
set -uo pipefail
cd "$(dirname "$0")/../.."
build=$1 py=$2
export LCM_DEFAULT_URL="udpm://239.255.76.67:7667?ttl=0"
tmp=$(mktemp -d)
cleanup() { kill "$ff" "$ticks" 2>/dev/null; wait 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
fail=0
"$build/bin/occ_feedforward" --input OCC_WHEEL_PLAN --output OCC_WHEEL_FF > "$tmp/ff.log" 2>&1 &
ff=$!
# Plans and wheel states of a robot driving at 20 mm/s, 100 ticks a second.
"$py" - "$build" > "$tmp/ticks.log" 2>&1 <<'PY' &
import sys, time
sys.path.insert(0, "tools")
import lcm, occlog
occ = occlog.import_types(sys.argv[1])
lc = lcm.LCM()
angle, seq = 0.0, 0
while True:
    utime = int(time.monotonic() * 1e6)
    angle += 0.02 / 0.03 * 0.01
    state = occ.wheel_state_t()
    state.utime, state.seq = utime, seq
    state.angle_rad, state.speed_m_s = [angle] * 4, [0.02] * 4
    state.torque_nm, state.valid = [0.1] * 4, [True] * 4
    lc.publish("OCC_WHEEL_STATE", state.encode())
    plan = occ.wheel_speeds_t()
    plan.utime, plan.seq, plan.stage = utime, seq, "plan"
    plan.speed_m_s, plan.enable = [0.02] * 4, True
    lc.publish("OCC_WHEEL_PLAN", plan.encode())
    seq += 1
    time.sleep(0.01)
PY
ticks=$!
sleep 1
out=$("$build/bin/occ_announce" --kind concave --gamma-deg 200 --wait-s 0.5 2>&1); rc=$?
if [ $rc -eq 2 ] && echo "$out" | grep -q "outside \[90, 180) for a concave edge"; then
  echo "ok: refused before sending: $out"
else
  echo "FAIL: a 200 deg concave edge: exit $rc: $out"; fail=1
fi
grep -q "operator" "$tmp/ff.log" && { echo "FAIL: the feedforward heard the refused one"; fail=1; }
out=$("$build/bin/occ_announce" --kind concave --gamma-deg 90 --distance-m 0.05 --wait-s 3 2>&1)
rc=$?
if [ $rc -eq 0 ] && echo "$out" | grep -q "reports the crossing active"; then
  echo "ok: taken: $(echo "$out" | tail -n 1)"
else
  echo "FAIL: a 90 deg concave edge: exit $rc: $out"; cat "$tmp/ff.log"; fail=1
fi
seq=$(echo "$out" | grep -o 'seq [0-9]*' | head -n 1 | cut -d ' ' -f 2)
[ -n "$seq" ] || { echo "FAIL: no seq printed: $out"; fail=1; }
out=$("$build/bin/occ_announce" --cancel 1 --wait-s 0.5 2>&1); rc=$?
if [ $rc -eq 1 ] && grep -q "cancel of operator seq 1: no such active announcement (active: operator seq $seq)" "$tmp/ff.log"; then
  echo "ok: a cancel of another seq refused by the feedforward"
else
  echo "FAIL: cancel of seq 1: exit $rc: $out"; cat "$tmp/ff.log"; fail=1
fi
out=$("$build/bin/occ_announce" --corrects "$seq" --kind concave --gamma-deg 200 2>&1); rc=$?
[ $rc -eq 2 ] || { echo "FAIL: a 200 deg correction: exit $rc: $out"; fail=1; }
out=$("$build/bin/occ_announce" --corrects "$seq" --kind concave --gamma-deg 90 --distance-m 0.04 \
  --wait-s 3 2>&1); rc=$?
if [ $rc -eq 0 ] && echo "$out" | grep -q "reports the correction taken"; then
  echo "ok: corrected: $(echo "$out" | tail -n 1)"
else
  echo "FAIL: correction of seq $seq: exit $rc: $out"; cat "$tmp/ff.log"; fail=1
fi
out=$("$build/bin/occ_announce" --cancel "$seq" --wait-s 3 2>&1); rc=$?
if [ $rc -eq 0 ] && echo "$out" | grep -q "reports the crossing cancelled" &&
   grep -q "cancels seq $seq" "$tmp/ff.log"; then
  echo "ok: cancelled: $(echo "$out" | tail -n 1)"
else
  echo "FAIL: cancel of seq $seq: exit $rc: $out"; cat "$tmp/ff.log"; fail=1
fi
"$build/bin/occ_announce" --gamma-deg 90 >/dev/null 2>&1; rc=$?
[ $rc -ge 100 ] && [ $rc -le 127 ] || { echo "FAIL: no --kind and no --cancel: exit $rc"; fail=1; }
grep -i "operator" "$tmp/ff.log" | head -n 6
exit $fail
