#!/usr/bin/env bash
# Installs everything OCC needs on a Debian 12 machine (run as root):
#   - the Debian packages listed in scripts/debian-packages.txt, via apt-get;
#   - a venv at .venv with the pinned packages of requirements.txt (lcm==1.5.3 first).
# Idempotent: a stamp records what was installed; a second run checks and returns.
# Debian's liblcm-dev (1.3.1) is never installed: it shares the SONAME and has a
# cross-talk bug; CMake links the venv's copy.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
stamp=.venv/.occ-setup-stamp
want=$(cat scripts/debian-packages.txt requirements.txt | sha256sum | cut -d' ' -f1)

packages=$(grep -vE '^\s*(#|$)' scripts/debian-packages.txt | tr '\n' ' ')
missing=$(dpkg-query -W -f='${Package} ${db:Status-Status}\n' $packages 2>/dev/null |
          awk '$2 != "installed" {print $1}'; for p in $packages; do
            dpkg-query -W "$p" >/dev/null 2>&1 || echo "$p"; done)
missing=$(echo "$missing" | sort -u | tr '\n' ' ' | xargs || true)

if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ] && [ -z "$missing" ]; then
  exit 0
fi

if [ -n "$missing" ]; then
  echo "[setup] apt-get install: $missing"
  if [ "$(id -u)" -ne 0 ]; then
    echo "[setup] error: packages missing and not root; run: sudo $0" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends $missing >/dev/null
fi
if dpkg-query -W liblcm-dev >/dev/null 2>&1; then
  echo "[setup] warning: Debian's liblcm-dev is installed; OCC never links it (RPATH to the venv)" >&2
fi

if [ ! -x .venv/bin/python ]; then
  echo "[setup] creating .venv"
  /usr/bin/python3 -m venv .venv
fi
echo "[setup] pip install -r requirements.txt"
.venv/bin/pip install -q --disable-pip-version-check -r requirements.txt
echo "$want" > "$stamp"
echo "[setup] done"
