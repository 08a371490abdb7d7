// occ_bench_kinematics: how long the configuration table of the thesis' reference
// triangle takes at 0.1 mm (target <= 5 ms, docs/DESIGN.md §7 style budget; figures only).
//
//   in:  --repeats N, --step-mm
//   out: stdout: median / min / max build times for the CLI range (front from 0 until the
//        rear has passed) and the simulator's range (front from -0.1 m to 0.1 m past the
//        last feature), the offset-path construction time, and At() cost per call
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <vector>

#include "kinematics/configuration.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Stats {
  double median_ms, min_ms, max_ms;
};

Stats Time(int repeats, const std::function<void()>& f) {
  std::vector<double> ms;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = Clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return {ms[ms.size() / 2], ms.front(), ms.back()};
}

void Print(const char* what, const Stats& s) {
  std::printf("%-52s median %8.3f ms  (min %.3f, max %.3f)\n", what, s.median_ms, s.min_ms,
              s.max_ms);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"OCC benchmark: configuration table build time of the reference triangle"};
  int repeats = 51;
  double step_mm = 0.1;
  app.add_option("--repeats", repeats, "builds per figure")->check(CLI::Range(1, 100000));
  app.add_option("--step-mm", step_mm, "table step [mm]")->check(CLI::Range(1e-3, 10.0));
  CLI11_PARSE(app, argc, argv);
  const double r = 0.030, a = 0.050, h = step_mm * 1e-3;
  const auto profile = occ::kin::ProfileFromSpec("triangle");
  const occ::kin::OffsetPath path(profile, r);
  size_t rows_cli = 0, rows_sim = 0;
  Print("offset path (triangle)", Time(repeats, [&] { occ::kin::OffsetPath p(profile, r); }));
  Print("table, front 0 .. rear past last feature", Time(repeats, [&] {
          rows_cli = occ::kin::ConfigurationTable::Build(path, a, h).rows().size();
        }));
  const double s_end = path.s_last_feature_m() + a + 0.1;
  Print("table, front -0.1 m .. 0.1 m past (simulator range)", Time(repeats, [&] {
          rows_sim = occ::kin::ConfigurationTable::Build(path, a, h, -0.1, s_end).rows().size();
        }));
  const auto table = occ::kin::ConfigurationTable::Build(path, a, h, -0.1, s_end);
  const int calls = 1000000;
  double sink = 0.0;
  const Stats at = Time(5, [&] {
    for (int i = 0; i < calls; ++i) sink += table.At(-0.1 + (s_end + 0.1) * i / calls).q_motor;
  });
  std::printf("rows: %zu (CLI range), %zu (simulator range) at %.3f mm\n", rows_cli, rows_sim,
              step_mm);
  std::printf("At(): %.1f ns per call (median of 5 x %d calls; checksum %.3f)\n",
              at.median_ms * 1e6 / calls, calls, sink);
  return 0;
}
