#!/usr/bin/env bash
# Formats the project's C++ sources with .clang-format; --check only reports.
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files --cached --others --exclude-standard -- \
  '*.h' '*.cc' '*.hpp' '*.cpp' | while read -r f; do [ -f "$f" ] && echo "$f"; done)
if [ "${1:-}" = "--check" ]; then
  bad=0
  for f in "${files[@]}"; do
    if ! clang-format --style=file "$f" | cmp -s - "$f"; then
      echo "not formatted: $f (run scripts/format.sh)"; bad=1
    fi
  done
  [ $bad -eq 0 ] && echo "${#files[@]} files formatted"
  exit $bad
fi
clang-format --style=file -i "${files[@]}"
