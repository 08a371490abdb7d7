#!/usr/bin/env bash
# A short occ_bench run (it enters its own private network namespace) writes a
# well-formed bench.json with every figure and prints the table. Asserts behaviour,
# never speed: the machine is shared.
# Usage: test/bench/bench_short_run_test.sh BUILD_DIR
set -uo pipefail
cd "$(dirname "$0")/../.."
build=${1:?usage: $0 BUILD_DIR}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$build/bin/occ_bench" --ticks 200 --block 100 --warmup-s 0.2 --composition-ticks 2000 \
  --sim-s 1 --sim-repeats 1 --kinematics-repeats 3 --lockstep-s 1 --out "$tmp/bench.json" \
  > "$tmp/out.txt" 2>&1
rc=$?
cat "$tmp/out.txt"
[ $rc -eq 0 ] || { echo "FAIL: occ_bench exited $rc"; exit 1; }
grep -q "targets (docs/DESIGN.md 7" "$tmp/out.txt" || { echo "FAIL: no table"; exit 1; }
.venv/bin/python - "$tmp/bench.json" <<'PY'
import json, sys
b = json.load(open(sys.argv[1]))
def need(cond, what):
    if not cond:
        print("FAIL:", what); sys.exit(1)
need(b["machine"]["nproc"] >= 1 and b["machine"]["kernel"], "machine")
rates = [r["rate_hz"] for r in b["pipeline"]]
need(rates == [500, 1000], f"pipeline rates {rates}")
for r in b["pipeline"]:
    for chain in ("pipeline", "relay"):
        c = r[chain]
        l = c["latency"]
        need(c["measured_ticks"] == 200, f"{chain} at {r['rate_hz']} Hz: measured {c['measured_ticks']}")
        need(l["count"] + c["lost_ticks"] == 200, f"{chain}: answered + lost != sent")
        need(l["count"] > 100, f"{chain} at {r['rate_hz']} Hz: only {l['count']} answers")
        need(0 < l["p50_us"] <= l["p90_us"] <= l["p99_us"] <= l["max_us"], f"{chain} percentiles {l}")
    need(r["p50_ratio"] > 0, "p50 ratio")
    need(r["announcements"] >= 1 and r["ff_crossing_fraction"] > 0, "feedforward never on a profile")
names = {(u["chain"], u["process"]) for u in b["usage"] if u["rate_hz"] == 500}
for n in ("drivetrain", "planar_control", "feedforward", "feedback", "tick_source"):
    need(("pipeline", n) in names, f"usage of {n}")
need(all(u["rss_kb"] > 0 and u["cpu_percent"] >= 0 for u in b["usage"]), "usage values")
c = b["composition"]
need(c["ticks"] == 2000 and 0 < c["stages"]["p50_us"] <= c["stages"]["p99_us"], "composition")
need(b["simulator"]["multiple_cpu"] > 0 and b["simulator"]["rate_hz"] == 1000, "simulator")
need(b["kinematics"]["rows"] > 0 and b["kinematics"]["build"]["p50_ms"] > 0, "kinematics")
graphs = {l["graph"]: l for l in b["lockstep"]}
need("config/graphs/sim.yaml" in graphs, "lockstep sim.yaml missing")
for g, l in graphs.items():
    need(l["ok"] and l["sim_s"] > 0.5 and l["multiple"] > 0, f"lockstep {g}: {l}")
need(len(b["targets"]) >= 6 and all("met" in t for t in b["targets"]), "targets")
print("ok: bench.json has every figure")
PY
