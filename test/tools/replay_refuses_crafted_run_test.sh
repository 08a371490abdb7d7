#!/usr/bin/env bash
# A run folder is data: occ replay refuses one whose run.json names a binary that is not a
# control node's, or passes a node a variable or a split word, and runs nothing.
set -uo pipefail
build=$1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

crafted() {  # run.json with one node $1 = argv (JSON list); an empty log beside it
  rm -rf "$tmp/run"; mkdir -p "$tmp/run"
  printf '{"nodes": {"drivetrain": %s}}\n' "$1" > "$tmp/run/run.json"
  : > "$tmp/run/run.lcmlog"
}
expect_refused() {  # $1: what the message must name
  local out rc
  out=$(.venv/bin/python tools/replay.py "$tmp/run" --build "$build" --lcm-bin /nonexistent 2>&1)
  rc=$?
  [ $rc -eq 2 ] || fail "exit $rc, expected 2: $out"
  echo "$out" | grep -qF -- "$1" || fail "'$1' not named: $out"
  [ -e "$tmp/pwned" ] && fail "the crafted command ran"
  [ -e "$tmp/run/replay" ] && fail "a replay graph was written"
  echo "ok: refused: $out"
}

crafted "[\"/bin/touch\", \"$tmp/pwned\"]"
expect_refused "'/bin/touch' is not a control node's binary"
crafted "[\"/usr/lib/occ/occ_drivetrain\", \"--config\", \"\${RUN_DIR}/../../x\"]"
expect_refused "holds whitespace or '\${'"
crafted "[\"occ_drivetrain\", \"--config x.yaml --calibration /etc/passwd\"]"
expect_refused "holds whitespace"
