#!/usr/bin/env bash
# --help works; a config with a bad value is rejected naming file, key and value.
set -uo pipefail
bin=$1
"$bin" --help | grep -q -- "--calibration" || { echo "FAIL --help"; exit 1; }
bad=$(mktemp); trap 'rm -f "$bad"' EXIT
printf 'mode: default\ndefault:\n  kp_m_s_per_nm: -1\n' > "$bad"
out=$("$bin" --config "$bad" 2>&1); rc=$?
[ $rc -eq 2 ] || { echo "FAIL exit $rc: $out"; exit 1; }
echo "$out" | grep -q "default.kp_m_s_per_nm: value -1 is out of range" || { echo "FAIL message: $out"; exit 1; }
echo "ok: --help, bad config rejected: $out"
