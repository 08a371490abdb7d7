// occ_bench_feedforward: cost of one FeedforwardController::Step while crossing an edge
// (figures only; the in-process budget of the whole cascade is 10 µs per tick).
//
//   in:  --profile concave|convex|iprofile, --repeats N
//   out: stdout: announcement (table build) time, median/max Step time over the crossing
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "feedforward/feedforward_controller.h"

namespace {

using Clock = std::chrono::steady_clock;
double Us(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"OCC benchmark: feedforward Step() cost over a scripted edge crossing"};
  std::string kind = "convex";
  int repeats = 5;
  app.add_option("--profile", kind, "edge kind")
      ->check(CLI::IsMember({"concave", "convex", "iprofile"}));
  app.add_option("--repeats", repeats, "crossings")->check(CLI::Range(1, 1000));
  CLI11_PARSE(app, argc, argv);
  occ::ff::Obstacle o;
  o.source = "bench";
  o.kind = kind;
  o.gamma_deg = kind == "concave" ? 90.0 : 270.0;
  o.size_m = kind == "iprofile" ? 0.010 : 0.0;
  o.distance_m = 0.01;
  o.direction = 1;
  const auto table = occ::kin::ConfigurationTable::Build(
      occ::kin::OffsetPath(occ::kin::ProfileFromSpec(occ::ff::FeedforwardController::SpecOf(o)),
                           0.030),
      0.050, 1e-4);
  std::vector<double> step_us, announce_us;
  for (int rep = 0; rep < repeats; ++rep) {
    occ::ff::FeedforwardController ff{occ::ff::FeedforwardConfig{}};
    const auto t0 = Clock::now();
    ff.Announce(o);
    announce_us.push_back(Us(Clock::now() - t0));
    occ::WheelSetpoints plan;
    plan.speed_m_s = {0.01, 0.01, 0.01, 0.01};
    plan.enable = true;
    for (double s = -0.01; ff.active() || s < 0.0; s += 0.01 * 0.002) {
      const auto c = table.At(s);
      occ::WheelState st;
      st.angle_rad = {c.motor_front_rad, c.motor_front_rad, c.motor_rear_rad, c.motor_rear_rad};
      st.valid = {true, true, true, true};
      const auto t1 = Clock::now();
      ff.Step(plan, &st, 0.002);
      step_us.push_back(Us(Clock::now() - t1));
    }
  }
  std::sort(step_us.begin(), step_us.end());
  std::sort(announce_us.begin(), announce_us.end());
  std::printf(
      "%s: announcement (table build) median %.0f us; Step median %.3f us, p99 %.3f us, "
      "max %.1f us over %zu ticks\n",
      kind.c_str(), announce_us[announce_us.size() / 2], step_us[step_us.size() / 2],
      step_us[step_us.size() * 99 / 100], step_us.back(), step_us.size());
  return 0;
}
