// Helpers shared by the tests of the feedback issue's targets (feedback_targets_test) and
// of the calibrated gain (calib_feedback_sim_test): one run of the in-process composition
// on a track with its §8 measures, and the reductions against another run.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "compose/composition.h"
#include "sim/physics/run.h"

namespace occ::compose::targets {

constexpr double kMaxTime_s = 200.0;
constexpr int kConcave1 = 0, kApex = 1, kConcave2 = 2;
inline const char* const kHorizontal = "sim/tracks/reference.yaml";
inline const char* const kUp = "sim/tracks/reference_wall_up.yaml";
inline const char* const kDown = "sim/tracks/reference_wall_down.yaml";

inline Stages Uncontrolled() { return Stages{}; }
inline Stages FbThesis() { return Stages{false, ff::Mode::kExact, true, feedback::Mode::kThesis}; }
inline Stages FbDefault() {
  return Stages{false, ff::Mode::kExact, true, feedback::Mode::kDefault};
}
inline Stages FfFb() { return Stages{true, ff::Mode::kExact, true, feedback::Mode::kDefault}; }

// Edits the composition's configuration before the run (perturbed robot, other gains).
using Edit = std::function<void(ComposeConfig*)>;

// The figures behind the assertions, in the test log (peak, absolute peak, fight per edge).
inline void Print(const char* name, const RunResult& r) {
  std::printf("%-14s slip %+.3f %%", name, 100.0 * r.slip);
  for (const EdgeResult& e : r.edges) {
    if (e.measures) {
      std::printf(" | peak %.3f abs %.3f fight %.3f", e.measures->edge_peak_nm,
                  e.measures->peak_abs_nm, e.measures->fight_nm);
    }
  }
  std::printf("\n");
}

inline RunResult RunMode(const std::string& track, const Stages& stages, const Edit& edit = {},
                         bool print = true) {
  ComposeConfig c = LoadComposeConfig(".", track, stages);
  if (edit) edit(&c);
  Composition composition(c);
  RunResult r = Run(&composition, kMaxTime_s);
  if (print) Print(track.c_str(), r);
  EXPECT_EQ(composition.rejected_announcements(), 0) << track;
  EXPECT_TRUE(r.finished) << track;
  EXPECT_EQ(r.edges.size(), 3u);
  for (const EdgeResult& e : r.edges) EXPECT_TRUE(e.measures.has_value());
  return r;
}

inline const sim::EdgeMeasures& Edge(const RunResult& r, int i) { return *r.edges.at(i).measures; }

inline double PeakReduction(const RunResult& run, const RunResult& ref, int i) {
  return sim::Reduction(Edge(run, i).edge_peak_nm, Edge(ref, i).edge_peak_nm);
}
inline double FightReduction(const RunResult& run, const RunResult& ref, int i) {
  return sim::Reduction(Edge(run, i).fight_nm, Edge(ref, i).fight_nm);
}
inline double AbsPeakReduction(const RunResult& run, const RunResult& ref, int i) {
  return sim::Reduction(Edge(run, i).peak_abs_nm, Edge(ref, i).peak_abs_nm);
}

// The exact-ratio drive of the simulator alone (ground truth q_m): the common-mode part.
inline std::vector<sim::EdgeMeasures> ExactRatio(const std::string& track) {
  const ComposeConfig c = LoadComposeConfig(".", track, Stages{});
  sim::Simulator sim(c.sim_robot, c.track, c.sim);
  const sim::RunResult r =
      sim::RunTrack(&sim, sim::Drive::kExactRatio, c.track.drive_speed_m_s, kMaxTime_s);
  std::vector<sim::EdgeMeasures> out;
  for (const auto& span : sim::CornerEdges(sim.path(), c.sim_robot.geometry.wheel_distance_m)) {
    out.push_back(*sim::MeasureEdge(r.samples, {span.begin_s_m, span.end_s_m}));
  }
  return out;
}

}  // namespace occ::compose::targets
