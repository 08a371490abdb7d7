// Helpers shared by the tests of the feedback issue's targets (feedback_targets_test) and
// of the calibrated gain (calib_feedback_sim_test): one run of the in-process composition
// on a track with its §8 measures, and the reductions against another run.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "compose/composition.h"
#include "compose/modes.h"
#include "compose/removable.h"
#include "sim/physics/run.h"

namespace occ::compose::targets {

constexpr double kMaxTime_s = 200.0;
constexpr int kConcave1 = 0, kApex = 1, kConcave2 = 2;
inline const char* const kHorizontal = "sim/tracks/reference.yaml";
inline const char* const kUp = "sim/tracks/reference_wall_up.yaml";
inline const char* const kDown = "sim/tracks/reference_wall_down.yaml";

// The modes of compose/modes.h the tests name.
inline Stages Uncontrolled() { return ModeStages("uncontrolled"); }
inline Stages FbThesis() { return ModeStages("fb_thesis"); }
inline Stages FbDefault() { return ModeStages("fb"); }
inline Stages FfFb() { return ModeStages("ff_fb"); }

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

// A drive of the simulator alone from ground truth (sim/physics/run.h) on the
// composition's simulated robot and track (`edit` applied, as for the controlled runs),
// with the §8 measures per edge of:
//   edges        the reported (current-based) wheel torques;
//   springs      the ground-truth spring torques;
//   equal_share  EqualShareReading below, rebuilt from the springs and the motion alone.
struct Reference {
  std::vector<sim::EdgeMeasures> edges, springs, equal_share;
};

// The common-mode floor rebuilt from ground truth, without the current: per tick the
// generalised load the springs carry, Q = sum_i tau_s,i j_i (j_i = dpsi_i/dsigma =
// (ds_i/dsigma)/r + dtheta/dsigma, the motor-side Jacobian of wheel i), shared equally,
// tau_i = sign(j_i) Q / sum_i |j_i| (the split with the smallest largest torque:
// sim/physics/measures.h), then read as the drive reads current, I k_t N eta (docs/DESIGN.md
// §8): a motor driving its wheel carries tau / (N eta), read as tau; a back-driven one
// carries tau eta / N, read as eta^2 tau; plus the motor's Coulomb and viscous friction
// times N eta. Nominal parameters; left out: the current noise, the rotor's acceleration
// torque and the drives' parameter spread.
inline std::vector<sim::MeasureSample> EqualShareReading(const sim::Simulator& sim,
                                                         const sim::RunResult& run) {
  const RobotConfig& robot = sim.robot();
  const double r = robot.geometry.wheel_radius_m, n = robot.gear_ratio;
  const double eta = robot.gear_efficiency;
  std::vector<sim::MeasureSample> out = run.samples;
  const std::vector<sim::Truth>& t = run.truths;
  for (size_t k = 0; k < out.size(); ++k) {
    const sim::BodyJacobians jac = sim.body().JacobiansAt(sim.body().SigmaForFront(t[k].s_front_m));
    const double j_front = jac.ds_front / r + jac.dpitch, j_rear = jac.ds_rear / r + jac.dpitch;
    double load = 0.0, sum_j = 0.0;
    for (int i = 0; i < kNumWheels; ++i) {
      const double j = IsFront(i) ? j_front : j_rear;
      load += t[k].spring_torque_nm[i] * j;
      sum_j += std::abs(j);
    }
    const size_t a = k > 0 ? k - 1 : k, b = k + 1 < out.size() ? k + 1 : k;
    for (int i = 0; i < kNumWheels; ++i) {
      const double j = IsFront(i) ? j_front : j_rear;
      const double tau = (j < 0.0 ? -load : load) / sum_j;
      const double omega =
          b > a ? (t[b].motor_angle_rad[i] - t[a].motor_angle_rad[i]) / (t[b].time_s - t[a].time_s)
                : 0.0;
      const double gear = tau * omega >= 0.0 ? tau : eta * eta * tau;
      const double friction = robot.motor.coulomb_friction_nm * ((omega > 0) - (omega < 0)) +
                              robot.motor.viscous_friction_nm_s_rad * omega;
      out[k].wheel_torque_nm[i] = gear + n * eta * friction;
    }
  }
  return out;
}

inline Reference ReferenceDrive(const std::string& track, sim::Drive drive, const Edit& edit = {}) {
  ComposeConfig c = LoadComposeConfig(".", track, Stages{});
  if (edit) edit(&c);
  sim::Simulator sim(c.sim_robot, c.track, c.sim);
  const sim::RunResult r =
      sim::RunTrack(&sim, drive, c.track.drive_speed_m_s, kMaxTime_s, /*keep_truth=*/true);
  EXPECT_TRUE(r.finished) << track;
  std::vector<sim::MeasureSample> springs = r.samples;
  for (size_t k = 0; k < springs.size(); ++k)
    springs[k].wheel_torque_nm = r.truths[k].spring_torque_nm;
  const std::vector<sim::MeasureSample> share = EqualShareReading(sim, r);
  Reference out;
  for (const auto& span : sim::CornerEdges(sim.path(), c.sim_robot.geometry.wheel_distance_m)) {
    const sim::EdgeFeature f{span.begin_s_m, span.end_s_m};
    out.edges.push_back(*sim::MeasureEdge(r.samples, f));
    out.springs.push_back(*sim::MeasureEdge(springs, f));
    out.equal_share.push_back(*sim::MeasureEdge(share, f));
  }
  return out;
}

// The exact-ratio drive of the simulator alone (ground truth q_m as speeds).
inline std::vector<sim::EdgeMeasures> ExactRatio(const std::string& track) {
  return ReferenceDrive(track, sim::Drive::kExactRatio).edges;
}

// The common-mode floor of every edge (sim/physics/measures.h): the q_m drive followed in
// position from ground truth, whose pairs do not fight in the springs.
inline Reference Floor(const std::string& track, const Edit& edit = {}) {
  return ReferenceDrive(track, sim::Drive::kExactPosition, edit);
}

}  // namespace occ::compose::targets
