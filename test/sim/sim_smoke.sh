#!/usr/bin/env bash
# Smoke test of the occ_sim binary: --help, a bad track file (error names file, key,
# value), a short run on memq:// (in-process LCM: no network traffic), and its refusal of a
# network LCM URL outside a private network namespace (this test runs on the host's).
set -euo pipefail
sim=$1
"$sim" --help | grep -q -- "--mode"
bad=$(mktemp --suffix=.yaml)
trap 'rm -f "$bad"' EXIT
printf 'spec: "convex:300"\nstart_s_m: -0.2\nend_s_m: 0.1\ndrive_speed_m_s: 0.01\n' >"$bad"
if out=$("$sim" --track "$bad" --lcm-url memq:// 2>&1); then
  echo "accepted a bad track"; exit 1
fi
echo "$out" | grep -q "$bad: spec: value 'convex:300'" || { echo "bad message: $out"; exit 1; }
"$sim" --track sim/tracks/reference.yaml --duration-s 0.2 --lcm-url memq:// 2>&1 | grep -q "stopped at 0.200 s"
# On this (shared) network the simulator refuses a network LCM URL, and sends nothing.
url='udpm://239.255.76.67:7667?ttl=0'
if out=$("$sim" --track sim/tracks/reference.yaml --duration-s 0.2 --lcm-url "$url" 2>&1); then
  echo "ran on the shared network: $out"; exit 1
fi
echo "$out" | grep -q "refusing to run on a shared network (LCM URL $url)" ||
  { echo "no refusal: $out"; exit 1; }
echo "$out" | grep -q "stopped at" && { echo "it ran: $out"; exit 1; }
"$sim" --help | grep -q -- "--allow-shared-network" || { echo "no --allow-shared-network"; exit 1; }
echo ok
