#!/usr/bin/env bash
# Asserts that every given binary resolves liblcm.so.1 inside LCM_LIBDIR (the venv's
# lcm 1.5.3 wheel), both through ldd and through its RPATH, and that the file it
# resolves to is the wheel's liblcm.so.1.5.3.
# Usage: check_lcm_linkage.sh LCM_LIBDIR BINARY...
set -euo pipefail
libdir=$(readlink -f "$1"); shift
status=0
for bin in "$@"; do
  resolved=$(ldd "$bin" | awk '$1 == "liblcm.so.1" {print $3}')
  if [ -z "$resolved" ]; then
    echo "FAIL $bin: does not link liblcm.so.1"; status=1; continue
  fi
  real=$(readlink -f "$resolved")
  case "$real" in
    "$libdir"/*) ;;
    *) echo "FAIL $bin: liblcm.so.1 -> $real, not inside $libdir"; status=1; continue ;;
  esac
  # The wheel ships liblcm.so.1 as a copy of liblcm.so.1.5.3 (no symlinks in wheels).
  if ! cmp -s "$real" "$libdir/liblcm.so.1.5.3"; then
    echo "FAIL $bin: $real is not the wheel's liblcm.so.1.5.3"; status=1; continue
  fi
  if ! readelf -d "$bin" | grep -E 'R(UN)?PATH' | grep -qF "$libdir"; then
    echo "FAIL $bin: RPATH does not name $libdir"; status=1; continue
  fi
  echo "ok   $bin: liblcm.so.1 -> $real"
done
exit $status
