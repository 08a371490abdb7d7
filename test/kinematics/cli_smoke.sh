#!/usr/bin/env bash
# Smoke test of occ_kinematics (run from the repo root): --help, the concave 90° table
# (q_motor 0.375 at the start, 8/3 just before the rear wheel reaches the kink, 1 once
# both wheels are on the wall) and exit 1 with the reason for a profile that folds.
set -euo pipefail
bin=$1
"$bin" --help >/dev/null
csv=$("$bin" --profile concave:90 --csv)
header=$(head -1 <<<"$csv")
[ "$header" = "s_front_mm,s_rear_mm,pitch_rad,q_centre,q_motor" ] || { echo "bad header: $header"; exit 1; }
tail -n +2 <<<"$csv" | awk -F, '
  NR == 1 { if ($1 != 0 || $5 - 0.375 > 1e-6 || 0.375 - $5 > 1e-6) { print "first row:", $0; bad = 1 } }
  $2 <= 0 { before = $5 }  # up to the rear reaching the kink
  $2 > 1e-9 { on_wall++; if ($5 - 1 > 1e-6 || 1 - $5 > 1e-6) { print "on the wall:", $0; bad = 1 } }
  END {
    if (before - 8 / 3 > 1e-4 || 8 / 3 - before > 1e-4) { print "before the kink:", before; bad = 1 }
    if (on_wall < 1) { print "table ends before both wheels are on the wall"; bad = 1 }
    exit bad
  }'
set +e
err=$("$bin" --profile "poly:-300,0;0,0;-150,259.8" --csv 2>&1 >/dev/null)
rc=$?
set -e
[ "$rc" = 1 ] || { echo "folding profile: exit $rc, expected 1"; exit 1; }
grep -q "folds" <<<"$err" || { echo "no reason given: $err"; exit 1; }
echo "occ_kinematics smoke test passed"
