#!/usr/bin/env bash
# Runs inside a private network namespace (test/netns_run.sh). Checks the launcher's
# supervision against small graphs of occ_test_node processes.
set -uo pipefail
launch=$1 graphs=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }
t_of() { grep -m1 "$2" "$1" | sed -E 's/^\[launch +([0-9.]+) s\].*/\1/'; }

# 1. Health-gated order: 'second' starts only after 'first' reports ready (0.4 s);
#    the graph ends cleanly when 'finisher' exits 0; the recording exists.
"$launch" "$graphs/ordered.yaml" --run-dir "$tmp/ordered" > "$tmp/ordered.out" 2>&1
rc=$?
check "ordered graph exits 0" "[ $rc -eq 0 ]"
ready=$(t_of "$tmp/ordered.out" "first: ready")
second=$(t_of "$tmp/ordered.out" "second: started")
check "second starts after first is ready ($ready s <= $second s)" \
  "awk 'BEGIN{exit !($ready >= 0.35 && $second >= $ready)}'"
check "per-node log files" "[ -f $tmp/ordered/first.log ] && [ -f $tmp/ordered/finisher.log ]"
check "lcm-logger recorded health messages" "[ -s $tmp/ordered/run.lcmlog ]"
check "run.json names every node's command" \
  "python3 -c 'import json,sys; n=json.load(open(\"$tmp/ordered/run.json\"))[\"nodes\"]; sys.exit(sorted(n)!=[\"finisher\",\"first\",\"second\"] or n[\"first\"][1]!=\"--name\")'"

# 2. restart: always -> the crashed node is back within 500 ms.
"$launch" "$graphs/respawn.yaml" --run-dir "$tmp/respawn" > "$tmp/respawn.out" 2>&1
rc=$?
check "respawn graph exits 0" "[ $rc -eq 0 ]"
crash=$(t_of "$tmp/respawn.out" "crasher: exited with status 134, restarting")
back=$(grep "crasher: started" "$tmp/respawn.out" | sed -n 2p | sed -E 's/^\[launch +([0-9.]+) s\].*/\1/')
check "crashed node restarted within 500 ms (exit $crash s, back $back s)" \
  "[ -n '$back' ] && awk 'BEGIN{exit !($back - $crash < 0.5)}'"

# 3. restart: never -> the graph stops, and the exit code says a node failed.
"$launch" "$graphs/never.yaml" --run-dir "$tmp/never" > "$tmp/never.out" 2>&1
rc=$?
check "restart: never crash stops the graph with exit 1 (got $rc)" "[ $rc -eq 1 ]"
check "the steady node was stopped" "grep -q 'steady: exited' $tmp/never.out"

# 4. A node that ignores SIGTERM is killed after its stop timeout.
"$launch" "$graphs/sigkill.yaml" --run-dir "$tmp/sigkill" > "$tmp/sigkill.out" 2>&1
rc=$?
check "SIGKILL after stop timeout" "grep -q 'stubborn: no exit .* sending SIGKILL' $tmp/sigkill.out"
check "a SIGKILLed node makes the exit code non-zero (got $rc)" "[ $rc -ne 0 ]"

# 5. Children never outlive the launcher, even one killed with SIGKILL (PR_SET_PDEATHSIG):
#    the nodes and the recorders are gone within 1 s.
"$launch" "$graphs/orphans.yaml" --run-dir "$tmp/orphans" --status-interval-s 0 \
  > "$tmp/orphans.out" 2>&1 &
launcher=$!
for _ in $(seq 100); do grep -q "orphan_b: ready" "$tmp/orphans.out" && break; sleep 0.05; done
check "orphans graph started" "grep -q 'orphan_b: ready' $tmp/orphans.out"
kids=$(pgrep -P $launcher | tr '\n' ' ')
check "the launcher has children before the kill ($kids)" "[ -n '$kids' ]"
kill -9 $launcher
wait $launcher 2>/dev/null
sleep 1
# Alive = exists and not a zombie (a dead child waits for its new parent to reap it).
alive() { [ -r "/proc/$1/stat" ] && ! awk '{exit $3 != "Z"}' "/proc/$1/stat"; }
left=$(for k in $kids; do alive "$k" && echo "$k"; done | tr '\n' ' ')
check "no child outlives a SIGKILLed launcher (left: '$left')" "[ -z '$left' ]"

# 6. A crash-looping node backs off (0.1 s doubling), is marked failed after 5 restarts in
#    60 s, and, being required, stops the graph; not required, the rest runs on and the
#    exit code says a node failed.
"$launch" "$graphs/crashloop.yaml" --run-dir "$tmp/loop" --status-interval-s 0 \
  > "$tmp/loop.out" 2>&1
rc=$?
check "required crash-looper stops the graph with exit 1 (got $rc)" "[ $rc -eq 1 ]"
check "it is marked failed after 5 restarts" \
  "grep -q 'looper: .*5 restarts within 60 s: marked failed' $tmp/loop.out"
check "the graph stops for it" "grep -q 'stopping graph: required node looper failed' $tmp/loop.out"
delays=$(grep -o 'restarting (restart [0-9]* in [0-9.]* s)' "$tmp/loop.out" | awk '{print $5}' | tr '\n' ' ')
check "restart delays double from 0.1 s ($delays)" "[ '$delays' = '0.10 0.20 0.40 0.80 1.60 ' ]"
# The measured gaps between an exit and the next start follow the delays (within 100 ms).
gaps=$(awk '/looper: exited/ {t=$2} /looper: started/ && t != "" {printf "%.2f ", $2 - t; t=""}' \
  "$tmp/loop.out" | sed 's/s\]//g')
check "measured restart gaps follow the delays ($gaps)" \
  "echo '$gaps' | awk '{d=0.1; for (i=1;i<=NF;i++) {if (\$i < d || \$i > d+0.1) exit 1; d*=2} exit NF!=5}'"
"$launch" "$graphs/crashloop.yaml" --set REQUIRED=false --run-dir "$tmp/loop2" \
  --status-interval-s 0 > "$tmp/loop2.out" 2>&1
rc=$?
check "a failed optional node leaves the graph running to its end, exit 1 (got $rc)" \
  "[ $rc -eq 1 ] && grep -q 'stopping graph: finisher finished' $tmp/loop2.out"

# 7. Liveness: a node whose health goes silent (alive, hung) is killed after 1 s of silence
#    and restarted; its second life runs on.
"$launch" "$graphs/liveness.yaml" --run-dir "$tmp/live" --status-interval-s 0 \
  > "$tmp/live.out" 2>&1
rc=$?
check "liveness graph ends cleanly after the restart (exit $rc)" \
  "grep -q 'stopping graph: finisher finished' $tmp/live.out"
check "the hung node is killed for its silent health" \
  "grep -q 'hanger: health silent for 1.[0-9]* s (liveness 1.00 s): SIGKILL' $tmp/live.out"
check "and restarted" "[ \$(grep -c 'hanger: started' $tmp/live.out) -eq 2 ]"

if [ $fail -ne 0 ]; then
  for f in "$tmp"/*.out; do echo "== $f"; cat "$f"; done
fi
exit $fail
