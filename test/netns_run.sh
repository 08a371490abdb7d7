#!/usr/bin/env bash
# Runs a command inside a private network namespace whose only interface is lo, with
# multicast enabled and routed on lo (docs/DESIGN.md §4). LCM udpm traffic of the command
# can never reach a real LAN. Needs root (CI and this machine run as root).
# Usage: test/netns_run.sh CMD [ARGS...]
set -euo pipefail
if [ $# -eq 0 ]; then
  echo "usage: $0 CMD [ARGS...]" >&2
  exit 2
fi
exec unshare -n -- sh -c '
  ip link set lo up &&
  ip link set lo multicast on &&
  ip route add 224.0.0.0/4 dev lo &&
  exec "$@"' netns_run "$@"
