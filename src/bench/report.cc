#include "bench/report.h"

#include <sys/utsname.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace occ::bench {

namespace {

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string Num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

// key: value pairs of one JSON object, in order.
class Object {
 public:
  Object& Add(const std::string& key, const std::string& raw) {
    items_.push_back(Quote(key) + ": " + raw);
    return *this;
  }
  Object& Str(const std::string& key, const std::string& v) { return Add(key, Quote(v)); }
  Object& Number(const std::string& key, double v) { return Add(key, Num(v)); }
  Object& Bool(const std::string& key, bool v) { return Add(key, v ? "true" : "false"); }
  std::string Render(int indent) const {
    const std::string pad(indent + 2, ' ');
    std::string out = "{";
    for (size_t i = 0; i < items_.size(); ++i) {
      out += (i ? ",\n" : "\n") + pad + items_[i];
    }
    return out + "\n" + std::string(indent, ' ') + "}";
  }

 private:
  std::vector<std::string> items_;
};

std::string Array(const std::vector<std::string>& items, int indent) {
  const std::string pad(indent + 2, ' ');
  std::string out = "[";
  for (size_t i = 0; i < items.size(); ++i) out += (i ? ",\n" : "\n") + pad + items[i];
  return out + "\n" + std::string(indent, ' ') + "]";
}

std::string SummaryJson(const Summary& s, const std::string& unit, int indent) {
  return Object()
      .Number("count", static_cast<double>(s.count))
      .Number("p50_" + unit, s.p50)
      .Number("p90_" + unit, s.p90)
      .Number("p99_" + unit, s.p99)
      .Number("max_" + unit, s.max)
      .Render(indent);
}

std::string ChainJson(const ChainResult& c, int indent) {
  return Object()
      .Add("latency", SummaryJson(c.latency_us, "us", indent + 2))
      .Number("measured_ticks", static_cast<double>(c.measured))
      .Number("lost_ticks", static_cast<double>(c.lost))
      .Number("hold_commands", static_cast<double>(c.holds))
      .Render(indent);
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

std::string ToJson(const Figures& f) {
  Object root;
  root.Add("machine", Object()
                          .Number("nproc", f.machine.nproc)
                          .Str("cpu_model", f.machine.cpu_model)
                          .Str("kernel", f.machine.kernel)
                          .Str("host", f.machine.host)
                          .Render(2));
  root.Str("utc", f.utc);
  std::vector<std::string> rates, usage;
  for (const RateResult& r : f.pipeline) {
    rates.push_back(Object()
                        .Number("rate_hz", r.rate_hz)
                        .Number("ticks", f.ticks)
                        .Number("block_ticks", f.block_ticks)
                        .Add("pipeline", ChainJson(r.pipeline, 6))
                        .Add("relay", ChainJson(r.relay, 6))
                        .Number("p50_ratio", r.p50_ratio)
                        .Number("target_p50_ratio_max", 1.5)
                        .Number("ff_crossing_fraction", r.ff_crossing_fraction)
                        .Number("announcements", static_cast<double>(r.announcements))
                        .Render(4));
    for (const ProcessUsage& u : r.usage) {
      usage.push_back(Object()
                          .Number("rate_hz", r.rate_hz)
                          .Str("chain", u.chain)
                          .Str("process", u.name)
                          .Number("cpu_percent", u.cpu_percent)
                          .Number("rss_kb", static_cast<double>(u.rss_kb))
                          .Number("peak_rss_kb", static_cast<double>(u.hwm_kb))
                          .Render(4));
    }
  }
  root.Add("pipeline", Array(rates, 2));
  root.Add("usage", Array(usage, 2));
  const CompositionResult& c = f.composition;
  root.Add("composition", Object()
                              .Number("ticks", static_cast<double>(c.ticks))
                              .Add("stages", SummaryJson(c.stage_us, "us", 4))
                              .Add("stages_on_profile", SummaryJson(c.stage_crossing_us, "us", 4))
                              .Add("empty_timing", SummaryJson(c.empty_us, "us", 4))
                              .Number("target_p50_us_max", 10.0)
                              .Render(2));
  root.Add("simulator", Object()
                            .Number("rate_hz", f.simulator.rate_hz)
                            .Number("sim_s", f.simulator.sim_s)
                            .Number("multiple_cpu", f.simulator.multiple_cpu)
                            .Number("multiple_wall", f.simulator.multiple_wall)
                            .Number("target_multiple_min", 1000.0)
                            .Render(2));
  std::vector<std::string> lockstep;
  for (const LockstepResult& l : f.lockstep) {
    lockstep.push_back(Object()
                           .Str("graph", l.graph)
                           .Bool("ok", l.ok)
                           .Str("error", l.error)
                           .Number("sim_s", l.sim_s)
                           .Number("wall_s", l.wall_s)
                           .Number("multiple", l.multiple)
                           .Number("target_multiple_min", 3.0)
                           .Str("run_dir", l.run_dir)
                           .Render(4));
  }
  root.Add("lockstep", Array(lockstep, 2));
  root.Add("kinematics", Object()
                             .Number("step_mm", f.kinematics.step_mm)
                             .Number("rows", static_cast<double>(f.kinematics.rows))
                             .Add("build", SummaryJson(f.kinematics.build_ms, "ms", 4))
                             .Number("target_p50_ms_max", 5.0)
                             .Render(2));
  std::vector<std::string> targets;
  for (const Target& t : Targets(f)) {
    targets.push_back(Object()
                          .Str("figure", t.figure)
                          .Number("value", t.value)
                          .Str("op", t.op)
                          .Number("limit", t.limit)
                          .Bool("met", t.met())
                          .Render(4));
  }
  root.Add("targets", Array(targets, 2));
  return root.Render(0) + "\n";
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
