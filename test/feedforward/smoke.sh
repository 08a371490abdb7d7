#!/usr/bin/env bash
# Smoke test of occ_feedforward (run from the repo root): --help exits 0; a bad config
# exits non-zero naming the key; a bad --mode is refused.
set -euo pipefail
bin=$1
"$bin" --help >/dev/null
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf 'mode: exact\ncam:\n  gain_per_s: -5\n' >"$tmp/bad.yaml"
set +e
err=$(timeout 10 "$bin" --config "$tmp/bad.yaml" --lcm-url memq:// 2>&1)
rc=$?
timeout 10 "$bin" --mode fastest --lcm-url memq:// >/dev/null 2>&1
rc_mode=$?
set -e
[ "$rc" != 0 ] || { echo "bad config accepted"; exit 1; }
grep -q "cam.gain_per_s" <<<"$err" || { echo "error does not name the key: $err"; exit 1; }
[ "$rc_mode" != 0 ] || { echo "bad --mode accepted"; exit 1; }
echo "occ_feedforward smoke test passed"
