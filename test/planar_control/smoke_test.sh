#!/usr/bin/env bash
# Smoke test of a node binary: --help works, and a file with a bad value given to FLAG
# (--config, --calibration, --mission) is rejected with exit code 2 and a message naming
# the file and the key.
# Usage: smoke_test.sh BINARY FLAG KEY BAD_YAML [EXTRA_ARGS...]
set -euo pipefail
bin=$1 flag=$2 key=$3 yaml=$4
shift 4
"$bin" --help | grep -q -- "--lcm-url"
"$bin" --help | grep -q -- "--config"
bad=$(mktemp --suffix=.yaml)
trap 'rm -f "$bad"' EXIT
printf '%b' "$yaml" >"$bad"
set +e
out=$("$bin" --lcm-url memq:// "$flag" "$bad" "$@" 2>&1)
rc=$?
set -e
if [ $rc -ne 2 ]; then
  echo "expected exit 2 for a bad config, got $rc: $out" >&2
  exit 1
fi
if ! grep -q -- "$bad: $key" <<<"$out"; then
  echo "error does not name '$bad: $key': $out" >&2
  exit 1
fi
echo "ok: $out"
