#include "bench/report.h"

#include <sys/utsname.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace occ::bench {

namespace {

// bench.json is written with nlohmann::json, which escapes every string and writes a NaN
// or infinite figure as null (JSON has no NaN); keys keep the order written here.
using Json = nlohmann::ordered_json;

Json SummaryJson(const Summary& s, const std::string& unit) {
  return {{"count", s.count},
          {"p50_" + unit, s.p50},
          {"p90_" + unit, s.p90},
          {"p99_" + unit, s.p99},
          {"max_" + unit, s.max}};
}

Json ChainJson(const ChainResult& c) {
  return {{"latency", SummaryJson(c.latency_us, "us")},
          {"measured_ticks", c.measured},
          {"lost_ticks", c.lost},
          {"hold_commands", c.holds}};
}

std::string FirstLine(const std::string& file, const std::string& key) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) {
      const size_t colon = line.find(':');
      return colon == std::string::npos ? ""
                                        : line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  }
  return "";
}

const char* Mark(bool met) { return met ? "ok" : "MISSED"; }

}  // namespace

Machine ThisMachine() {
  Machine m;
  m.nproc = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
  m.cpu_model = FirstLine("/proc/cpuinfo", "model name");
  utsname u{};
  if (uname(&u) == 0) {
    m.kernel = std::string(u.sysname) + " " + u.release + " " + u.machine;
    m.host = u.nodename;
  }
  return m;
}

std::vector<Target> Targets(const Figures& f) {
  std::vector<Target> t;
  for (const RateResult& r : f.pipeline) {
    char name[64];
    std::snprintf(name, sizeof(name), "pipeline/relay p50 at %.0f Hz", r.rate_hz);
    t.push_back({name, r.p50_ratio, "<=", 1.5});
  }
  t.push_back({"in-process composition p50 [us]", f.composition.stage_us.p50, "<=", 10.0});
  t.push_back({"simulator physics at 1 kHz [x real time]", f.simulator.multiple_cpu, ">=", 1000.0});
  for (const LockstepResult& l : f.lockstep) {
    if (l.ok) t.push_back({"lockstep " + l.graph + " [x real time]", l.multiple, ">=", 3.0});
  }
  t.push_back({"kinematics table 0.1 mm p50 [ms]", f.kinematics.build_ms.p50, "<=", 5.0});
  return t;
}

namespace {

// "pipeline": per rate, both chains' latencies and the ratio; "usage": per process.
void AddPipeline(const Figures& f, Json* root) {
  Json rates = Json::array(), usage = Json::array();
  for (const RateResult& r : f.pipeline) {
    rates.push_back({{"rate_hz", r.rate_hz},
                     {"ticks", f.ticks},
                     {"block_ticks", f.block_ticks},
                     {"pipeline", ChainJson(r.pipeline)},
                     {"relay", ChainJson(r.relay)},
                     {"p50_ratio", r.p50_ratio},
                     {"target_p50_ratio_max", 1.5},
                     {"ff_crossing_fraction", r.ff_crossing_fraction},
                     {"announcements", r.announcements}});
    for (const ProcessUsage& u : r.usage) {
      usage.push_back({{"rate_hz", r.rate_hz},
                       {"chain", u.chain},
                       {"process", u.name},
                       {"cpu_percent", u.cpu_percent},
                       {"rss_kb", u.rss_kb},
                       {"peak_rss_kb", u.hwm_kb}});
    }
  }
  (*root)["pipeline"] = rates;
  (*root)["usage"] = usage;
}

// "composition" and "simulator": the in-process timings.
void AddInProcess(const Figures& f, Json* root) {
  const CompositionResult& c = f.composition;
  (*root)["composition"] = {{"ticks", c.ticks},
                            {"stages", SummaryJson(c.stage_us, "us")},
                            {"stages_on_profile", SummaryJson(c.stage_crossing_us, "us")},
                            {"empty_timing", SummaryJson(c.empty_us, "us")},
                            {"target_p50_us_max", 10.0}};
  (*root)["simulator"] = {{"rate_hz", f.simulator.rate_hz},
                          {"sim_s", f.simulator.sim_s},
                          {"multiple_cpu", f.simulator.multiple_cpu},
                          {"multiple_wall", f.simulator.multiple_wall},
                          {"target_multiple_min", 1000.0}};
}

}  // namespace

std::string ToJson(const Figures& f) {
  Json root;
  root["machine"] = {{"nproc", f.machine.nproc},
                     {"cpu_model", f.machine.cpu_model},
                     {"kernel", f.machine.kernel},
                     {"host", f.machine.host}};
  root["utc"] = f.utc;
  AddPipeline(f, &root);
  AddInProcess(f, &root);
  Json& lockstep = root["lockstep"] = Json::array();
  for (const LockstepResult& l : f.lockstep) {
    lockstep.push_back({{"graph", l.graph},
                        {"ok", l.ok},
                        {"error", l.error},
                        {"sim_s", l.sim_s},
                        {"wall_s", l.wall_s},
                        {"multiple", l.multiple},
                        {"target_multiple_min", 3.0},
                        {"run_dir", l.run_dir}});
  }
  root["kinematics"] = {{"step_mm", f.kinematics.step_mm},
                        {"rows", f.kinematics.rows},
                        {"build", SummaryJson(f.kinematics.build_ms, "ms")},
                        {"target_p50_ms_max", 5.0}};
  Json& targets = root["targets"] = Json::array();
  for (const Target& t : Targets(f)) {
    targets.push_back({{"figure", t.figure},
                       {"value", t.value},
                       {"op", t.op},
                       {"limit", t.limit},
                       {"met", t.met()}});
  }
  return root.dump(2) + "\n";
}

std::string ToTable(const Figures& f) {
  std::ostringstream o;
  char line[256];
  o << "machine: " << f.machine.nproc << " CPU(s), " << f.machine.cpu_model << ", "
    << f.machine.kernel << "\n\n";
  std::snprintf(line, sizeof(line), "%-34s %9s %9s %9s %9s %6s\n", "latency tick -> command [us]",
                "p50", "p90", "p99", "max", "lost");
  o << line;
  for (const RateResult& r : f.pipeline) {
    for (const auto& [name, c] :
         {std::pair<const char*, const ChainResult&>{"pipeline", r.pipeline},
          std::pair<const char*, const ChainResult&>{"relay", r.relay}}) {
      char label[64];
      std::snprintf(label, sizeof(label), "%s, %.0f Hz, %lld ticks", name, r.rate_hz,
                    static_cast<long long>(c.measured));
      std::snprintf(line, sizeof(line), "  %-32s %9.0f %9.0f %9.0f %9.0f %6lld\n", label,
                    c.latency_us.p50, c.latency_us.p90, c.latency_us.p99, c.latency_us.max,
                    static_cast<long long>(c.lost));
      o << line;
    }
    std::snprintf(line, sizeof(line),
                  "  feedforward on a profile in %.0f %% of the pipeline's ticks, %lld hold "
                  "commands\n",
                  100 * r.ff_crossing_fraction, static_cast<long long>(r.pipeline.holds));
    o << line;
  }
  for (const RateResult& r : f.pipeline) {
    if (r.usage.empty()) continue;
    std::snprintf(line, sizeof(line), "\nper process at %.0f Hz %12s %10s %10s\n", r.rate_hz,
                  "CPU [%]", "RSS [kB]", "peak [kB]");
    o << line;
    for (const ProcessUsage& u : r.usage) {
      std::snprintf(line, sizeof(line), "  %-8s %-20s %9.1f %10lld %10lld\n", u.chain.c_str(),
                    u.name.c_str(), u.cpu_percent, static_cast<long long>(u.rss_kb),
                    static_cast<long long>(u.hwm_kb));
      o << line;
    }
  }
  const CompositionResult& c = f.composition;
  std::snprintf(line, sizeof(line),
                "\nin-process stages per tick [us]: p50 %.2f, p90 %.2f, p99 %.2f, max %.0f "
                "(%lld ticks; on a profile p50 %.2f, p99 %.2f)\n",
                c.stage_us.p50, c.stage_us.p90, c.stage_us.p99, c.stage_us.max,
                static_cast<long long>(c.ticks), c.stage_crossing_us.p50, c.stage_crossing_us.p99);
  o << line;
  std::snprintf(line, sizeof(line), "  clock reads around nothing: p50 %.2f, p99 %.2f, max %.0f\n",
                c.empty_us.p50, c.empty_us.p99, c.empty_us.max);
  o << line;
  std::snprintf(line, sizeof(line),
                "simulator physics at %.0f Hz: %.0fx real time by CPU time, %.0fx by wall clock\n",
                f.simulator.rate_hz, f.simulator.multiple_cpu, f.simulator.multiple_wall);
  o << line;
  for (const LockstepResult& l : f.lockstep) {
    if (l.ok) {
      std::snprintf(line, sizeof(line), "lockstep %s: %.1f s simulated in %.2f s wall: %.1fx\n",
                    l.graph.c_str(), l.sim_s, l.wall_s, l.multiple);
    } else {
      std::snprintf(line, sizeof(line), "lockstep %s: FAILED: %s\n", l.graph.c_str(),
                    l.error.c_str());
    }
    o << line;
  }
  std::snprintf(line, sizeof(line),
                "kinematics table (triangle, %.1f mm, %lld rows): p50 %.2f ms, max %.2f ms\n\n",
                f.kinematics.step_mm, static_cast<long long>(f.kinematics.rows),
                f.kinematics.build_ms.p50, f.kinematics.build_ms.max);
  o << line;
  o << "targets (docs/DESIGN.md 7; medians and ratios of this run):\n";
  for (const Target& t : Targets(f)) {
    std::snprintf(line, sizeof(line), "  %-44s %10.2f %s %-8g %s\n", t.figure.c_str(), t.value,
                  t.op.c_str(), t.limit, Mark(t.met()));
    o << line;
  }
  o << "(p99 and max include this VM's scheduling stalls: see BENCHMARKS.md)\n";
  return o.str();
}

}  // namespace occ::bench
