#!/usr/bin/env bash
# `./occ COMMAND --help` for every command the front lists: exit 0, a usage text, and no
# side effect: out/demo/ survives (demo used to delete it and run), the sources stay as
# they are (format used to reformat the tree), and nothing long runs (test, demo).
set -uo pipefail
cd "$(dirname "$0")/../.."
fail=0
marker=out/demo/.occ-help-test-$$
mkdir -p out/demo && touch "$marker"
before=$(git status --porcelain 2>/dev/null | sha256sum)
commands=$(./occ --help | awk '/^  [a-z][a-z]+ / {print $1}')
[ -n "$commands" ] || { echo "FAIL: no commands in ./occ --help"; exit 1; }
for c in $commands; do
  out=$(timeout 20 ./occ "$c" --help 2>&1); rc=$?
  if [ $rc -ne 0 ] || ! echo "$out" | grep -qi "usage"; then
    echo "FAIL: ./occ $c --help: exit $rc: $(echo "$out" | head -3)"; fail=1
  else
    echo "ok: ./occ $c --help ($(echo "$out" | wc -l) lines)"
  fi
done
[ -f "$marker" ] || { echo "FAIL: out/demo was touched by a --help"; fail=1; }
rm -f "$marker"
after=$(git status --porcelain 2>/dev/null | sha256sum)
[ "$before" = "$after" ] || { echo "FAIL: a --help changed the checkout"; fail=1; }
exit $fail
