#!/usr/bin/env bash
# Inside a private network namespace: one process subscribes, another publishes a
# motor_state_t on udpm; the subscriber must receive it with every field intact.
set -euo pipefail
tool=$1
url="udpm://239.255.76.67:7667?ttl=0"
"$tool" --lcm-url "$url" receive --timeout-ms 5000 --seq 4242 &
receiver=$!
sleep 0.3
"$tool" --lcm-url "$url" send --seq 4242 --repeat 20
wait $receiver
