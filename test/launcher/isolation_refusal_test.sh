#!/usr/bin/env bash
# Outside any private namespace: a simulator graph with --no-isolation is refused;
# without it, the launcher moves itself into a private network namespace and runs.
set -uo pipefail
launch=$1 graphs=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
out=$("$launch" "$graphs/simulated.yaml" --no-isolation --run-dir "$tmp/a" 2>&1)
rc=$?
echo "$out"
[ $rc -eq 2 ] || { echo "FAIL expected exit 2, got $rc"; exit 1; }
echo "$out" | grep -q "refusing to run simulator graph" || { echo "FAIL no refusal message"; exit 1; }
out=$("$launch" "$graphs/simulated.yaml" --run-dir "$tmp/b" 2>&1)
rc=$?
echo "$out"
[ $rc -eq 0 ] || { echo "FAIL isolated run exited $rc"; exit 1; }
echo "$out" | grep -q "(private network namespace)" || { echo "FAIL not isolated"; exit 1; }
echo "ok: refused on the shared network, ran isolated"
