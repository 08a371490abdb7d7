#!/usr/bin/env bash
# Inside a private network namespace (test/netns_run.sh): occ_sim in lockstep on the
# reference track, driven by a separate equal-speed command process over udpm; the
# command process prints the per-edge torque peaks and must see every edge window.
set -euo pipefail
sim=$1 drive=$2
track=${3:-sim/tracks/reference.yaml}
url="udpm://239.255.76.67:7667?ttl=0"
"$drive" --lcm-url "$url" --track "$track" ${CSV:+--csv "$CSV"} &
driver=$!
sleep 0.3
"$sim" --lcm-url "$url" --track "$track" --mode lockstep --rate-hz 500 --seed 1
wait $driver
