#!/usr/bin/env bash
# `cmake --install` into a temporary prefix, then the install on its own: every installed
# binary links the prefix's liblcm.so.1 through RPATH $ORIGIN/../lib and nothing in the
# checkout; then, with the checkout, its build tree and its venv hidden (a private mount
# namespace with an empty tmpfs over each: the venv "moved aside" for this test only, so
# the tests running beside it keep theirs), from another working directory:
# occ_calibrate --help, a stage's --check on its default configs (P/share/occ), the
# simulator graph from P/share/occ/config/graphs/sim.yaml with a recording, and an
# external CMake project built with find_package(occ CONFIG) against the prefix.
# Needs root (mount and network namespaces). Usage: install_test.sh BUILD_DIR
set -euo pipefail
build=$(readlink -f "$1")
src=$(cd "$(dirname "$0")/../.." && pwd)
venv=$(readlink -f "$src/.venv")
tmp=$(mktemp -d /tmp/occ-install-test.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
P=$tmp/prefix
fail() { echo "FAIL: $*"; exit 1; }

cmake --install "$build" --prefix "$P" >/dev/null
echo "installed into $P: $(ls "$P/bin" | wc -l) programs in bin/"

# Test helpers and benchmarks stay in the build tree.
for t in occ_test_node occ_can_vm_probe occ_lcm_exchange occ_sim_equal_drive occ_bench \
         occ_bench_relay occ_compose_run; do
  [ ! -e "$P/bin/$t" ] || fail "$t is installed (a test or checkout tool)"
done
for f in "$P"/bin/occ_*; do
  rpath=$(readelf -d "$f" | sed -n 's/.*(R\(UN\)\{0,1\}PATH).*\[\(.*\)\]/\2/p')
  [ "$rpath" = '$ORIGIN/../lib' ] || fail "$f: RPATH '$rpath', expected \$ORIGIN/../lib"
  lcm=$(ldd "$f" | awk '$1 == "liblcm.so.1" {print $3}')  # occ_kinematics has no LCM
  if [ -n "$lcm" ] && [ "$(readlink -f "$lcm")" != "$P/lib/liblcm.so.1" ]; then
    fail "$f: liblcm.so.1 -> '$lcm'"
  fi
  if ldd "$f" | grep -E "$src/|$venv/"; then fail "$f resolves a library in the checkout"; fi
done
echo "ok: every P/bin/occ_* has RPATH \$ORIGIN/../lib; liblcm.so.1 -> P/lib/liblcm.so.1; nothing in the checkout"

cat > "$tmp/hidden.sh" <<'EOF'
set -euo pipefail
P=$1 work=$2; shift 2
for d in "$@"; do if [ -d "$d" ]; then mount -t tmpfs -o size=1m occ-hidden "$d"; fi; done
for d in "$@"; do
  if [ -n "$(ls -A "$d" 2>/dev/null)" ]; then echo "FAIL: $d still visible"; exit 1; fi
done
echo "hidden: $*"
cd "$work"
"$P/bin/occ_calibrate" --help | head -1 | cut -c1-90
"$P/bin/occ_drivetrain" --check > check.log 2>&1 || { cat check.log; exit 1; }
echo "ok: occ_drivetrain --check on P/share/occ/config/{robot,drivetrain}.yaml"
if ! "$P/bin/occ_launch" "$P/share/occ/config/graphs/sim.yaml" --set DURATION_S=2 \
     --run-dir "$work/run" --status-interval-s 0 > launch.log 2>&1; then
  tail -20 launch.log; exit 1
fi
[ -s "$work/run/run.lcmlog" ] || { echo "FAIL: no recording"; ls -l "$work/run"; exit 1; }
echo "ok: sim graph from the prefix ended cleanly: run.lcmlog $(stat -c %s "$work/run/run.lcmlog") bytes"
EOF
mkdir -p "$tmp/work"
env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME="$tmp" \
  unshare -m -- bash "$tmp/hidden.sh" "$P" "$tmp/work" "$venv" "$build" "$src"

# An external project against the prefix (its own build, checkout visible or not).
mkdir -p "$tmp/ext"
cat > "$tmp/ext/CMakeLists.txt" <<'EOF'
cmake_minimum_required(VERSION 3.25)
project(occ_external CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(occ 0.1 CONFIG REQUIRED)
add_executable(ext ext.cc)
target_link_libraries(ext occ::common occ::lcmtypes)
EOF
cat > "$tmp/ext/ext.cc" <<'EOF'
#include <cstdio>
#include <vector>

#include "common/share.h"
#include "occ/estop_t.hpp"

int main() {
  occ::estop_t m{};
  std::vector<uint8_t> buf(m.getEncodedSize());
  const int n = m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  std::printf("estop_t: %d bytes; robot config: %s\n", n,
              occ::ResolveShared("config/robot.yaml").c_str());
  return n > 0 ? 0 : 1;
}
EOF
env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME="$tmp" OCC_SHARE="$P/share/occ" bash -c '
  set -e
  cmake -S "$1/ext" -B "$1/ext/build" -G Ninja -DCMAKE_PREFIX_PATH="$2" >/dev/null
  ninja -C "$1/ext/build" >/dev/null
  cd "$1" && ext/build/ext' ext "$tmp" "$P"
echo "ok: find_package(occ CONFIG) + occ::common + occ::lcmtypes build and run"
