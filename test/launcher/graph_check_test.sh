#!/usr/bin/env bash
# occ_launch --check: every shipped graph passes; copies of robot.yaml with a wrong flag, a
# missing config file and a bad config value each fail, naming the node and the flag or
# file; occ_launch refuses to start a graph that fails its check.
set -uo pipefail
launch=$1
graphs=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

for g in "$graphs"/*.yaml; do
  out=$("$launch" --check "$g" 2>&1) || fail "$(basename "$g") fails its check: $out"
  echo "$out" | grep -q "FAILED" && fail "$(basename "$g"): $out"
  n=$(echo "$out" | grep -c ": ok$")
  [ "$n" -ge 1 ] || fail "$(basename "$g"): no node checked: $out"
  echo "ok: $(basename "$g"): $n nodes pass their check"
done

# Expects `occ_launch --check GRAPH` to exit 2 with a FAILED line naming NODE and WORD.
expect_failure() {
  local graph=$1 node=$2 word=$3 out rc
  out=$("$launch" --check "$graph" 2>&1); rc=$?
  [ $rc -eq 2 ] || fail "$graph: exit $rc, expected 2: $out"
  echo "$out" | grep "FAILED" | grep -q "node $node " || fail "$graph: $node not named: $out"
  echo "$out" | grep "node $node " | grep -qF -- "$word" || fail "$graph: '$word' not named: $out"
  echo "ok: $(basename "$graph"): $(echo "$out" | grep FAILED)"
}

robot="$graphs/robot.yaml"
sed 's|occ_drivetrain --robot|occ_drivetrain --no-such-flag --robot|' "$robot" > "$tmp/wrong_flag.yaml"
expect_failure "$tmp/wrong_flag.yaml" drivetrain "--no-such-flag"

sed 's|config/feedforward.yaml|config/no_such_feedforward.yaml|' "$robot" > "$tmp/missing_file.yaml"
expect_failure "$tmp/missing_file.yaml" feedforward "no_such_feedforward.yaml"

printf 'mode: default\ndefault:\n  kp_m_s_per_nm: -1\n' > "$tmp/bad_feedback.yaml"
sed "s|--config \${REPO}/config/feedback.yaml|--config $tmp/bad_feedback.yaml|" "$robot" \
  > "$tmp/bad_value.yaml"
expect_failure "$tmp/bad_value.yaml" feedback "kp_m_s_per_nm: value -1 is out of range"

# The launcher itself refuses to start it (and starts nothing).
out=$(timeout 20 "$launch" "$tmp/bad_value.yaml" --no-record --run-dir "$tmp/run" 2>&1); rc=$?
[ $rc -eq 2 ] || fail "occ_launch started a graph that fails its check (exit $rc): $out"
echo "$out" | grep -q "fails its check: not started" || fail "no refusal message: $out"
ls "$tmp/run"/*.log > /dev/null 2>&1 && fail "nodes were started: $(ls "$tmp/run")"
echo "ok: occ_launch refuses a graph that fails its check"
