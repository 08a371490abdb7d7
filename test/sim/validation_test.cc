// Validation over whole tracks (issue 4's list): edge peaks, exact-ratio fight
// reduction (speed and position following), slip, step halving, energy balance,
// crossing at the 4 N m rating.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>

#include "common/motor_status.h"
#include "sim/physics/measures.h"
#include "sim_test_util.h"

namespace occ::sim {
namespace {

using testing::ShippedRobot;

struct TrackRun {
  RunResult run;
  std::vector<EdgeMeasures> edges;
  std::vector<EdgeMeasures> spring_edges;  // the same measures on the true spring torques
  EnergyBalance energy;
  bool detached = false;
};

TrackRun RunOn(const Track& track, Drive drive, double substep_s = 0.0005, uint64_t seed = 1) {
  const RobotConfig robot = ShippedRobot();
  SimOptions o;
  o.max_substep_s = substep_s;
  o.seed = seed;
  Simulator sim(robot, track, o);
  TrackRun out;
  out.run = RunTrack(&sim, drive, track.drive_speed_m_s, 300.0, /*keep_truth=*/true);
  std::vector<MeasureSample> springs = out.run.samples;
  for (size_t k = 0; k < springs.size(); ++k) {
    springs[k].wheel_torque_nm = out.run.truths[k].spring_torque_nm;
  }
  out.run.truths.clear();
  for (const EdgeSpan& e : CornerEdges(sim.path(), robot.geometry.wheel_distance_m)) {
    const auto m = MeasureEdge(out.run.samples, {e.begin_s_m, e.end_s_m});
    const auto s = MeasureEdge(springs, {e.begin_s_m, e.end_s_m});
    EXPECT_TRUE(m.has_value() && s.has_value()) << track.source_file << ": window not covered";
    if (m && s) {
      out.edges.push_back(*m);
      out.spring_edges.push_back(*s);
    }
  }
  out.energy = sim.energy();
  out.detached = sim.truth().detached;
  return out;
}

// Runs are shared between tests (each takes ~0.1-0.3 s).
const TrackRun& Cached(const std::string& name, Drive drive) {
  static std::map<std::pair<std::string, int>, TrackRun> cache;
  const auto key = std::make_pair(name, static_cast<int>(drive));
  auto it = cache.find(key);
  if (it == cache.end()) {
    it = cache.emplace(key, RunOn(LoadTrack("sim/tracks/" + name + ".yaml"), drive)).first;
  }
  return it->second;
}

const char* const kTracks[] = {"reference", "concave_90", "concave_135", "convex_270",
                               "iprofile_10"};

TEST(Validation, TheRobotCrossesEveryShippedTrackAtTheFourNewtonMetreRating) {
  for (const char* name : {"reference", "concave_90", "concave_135", "convex_270", "iprofile_10",
                           "reference_wall_up", "reference_wall_down", "reference_overhead"}) {
    for (Drive d : {Drive::kEqual, Drive::kExactRatio, Drive::kExactPosition}) {
      const TrackRun& r = Cached(name, d);
      EXPECT_TRUE(r.run.finished) << name << (r.run.stalled ? ": stalled" : ": time limit");
      EXPECT_FALSE(r.detached) << name;
    }
  }
}

// Equal set speeds: the motors fight the geometry at every edge (thesis Fig. D.5): the
// edge at least triples the straight-plate torque, and a steeper edge adds more. On the
// single-edge tracks; on the reference track the apex leaves the drives wound up (their
// anti-windup drops the position error while current-limited), so its last edge starts
// from a loaded baseline (sim/README.md).
TEST(Validation, EqualSpeedsPeakAtEveryEdgeAndSteeperEdgesPeakHigher) {
  for (const char* name : {"concave_90", "concave_135", "convex_270", "iprofile_10"}) {
    const TrackRun& r = Cached(name, Drive::kEqual);
    for (size_t e = 0; e < r.edges.size(); ++e) {
      const EdgeMeasures& m = r.edges[e];
      std::printf(
          "[uncontrolled] %s edge %zu: peak |tau| %.3f N m, edge peak %.3f N m, fight %.3f "
          "N m, common-mode %.3f N m\n",
          name, e, m.peak_abs_nm, m.edge_peak_nm, m.fight_nm, m.common_nm);
      const double straight = m.peak_abs_nm - m.edge_peak_nm;  // that motor's baseline median
      EXPECT_GT(m.peak_abs_nm, 3.0 * straight) << name << " edge " << e;
    }
  }
  EXPECT_GT(Cached("concave_90", Drive::kEqual).edges[0].edge_peak_nm,
            Cached("concave_135", Drive::kEqual).edges[0].edge_peak_nm);
  const Track convex_225 = ParseTrack(
      "spec: \"convex:225\"\nstart_s_m: -0.15\nend_s_m: 0.15\ndrive_speed_m_s: 0.01\n", "c225");
  const TrackRun c225 = RunOn(convex_225, Drive::kEqual);
  ASSERT_EQ(c225.edges.size(), 1u);
  EXPECT_GT(Cached("convex_270", Drive::kEqual).edges[0].edge_peak_nm, c225.edges[0].edge_peak_nm);
}

// Set speeds that follow the exact motor ratio q_m (issue 4): the fight nearly vanishes
// (DESIGN.md §8: >= 90 % fight reduction); what remains of the edge peak is common-mode.
// Printed for every edge of every track, with the remaining edge peak and common-mode
// part. Asserted where the physics allows it on the §8 (current-based) measure; three
// edges miss it for reasons measured in sim/README.md ("Validation 4"):
// - the reference apex and the I-profile: the common-mode load swings while one pair's
//   motor Jacobian passes through zero. Speed targets let the springs share it in
//   proportion to the Jacobians (a true spring fight, 0.60 / 0.65 N m); shared equally
//   (ExactPositionDrive: spring fight 0.05 / 0.09 N m) the nearly stopped motor must run
//   backward against its spring, and a back-driven drive's current reads eta^2 of its
//   spring torque, plus its Coulomb friction reverses and its rotor accelerates;
// - the reference track's third edge: the uncontrolled run starts it wound up, so its
//   fight is 0.11 N m and 90 % would need <= 0.011 N m, below what the 5 mA current
//   noise alone gives the measure (~0.018 N m).
const std::set<std::pair<std::string, size_t>> kFightExempt = {
    {"reference", 1}, {"reference", 2}, {"iprofile_10", 0}};

TEST(Validation, ExactMotorRatioRemovesTheFrontRearFight) {
  for (const char* name : kTracks) {
    const TrackRun& u = Cached(name, Drive::kEqual);
    const TrackRun& c = Cached(name, Drive::kExactRatio);
    ASSERT_EQ(u.edges.size(), c.edges.size());
    for (size_t e = 0; e < u.edges.size(); ++e) {
      const double fight = Reduction(c.edges[e].fight_nm, u.edges[e].fight_nm);
      const double peak = Reduction(c.edges[e].edge_peak_nm, u.edges[e].edge_peak_nm);
      std::printf(
          "[exact q_m] %s edge %zu: fight %.3f -> %.3f N m (%.1f %%), edge peak %.3f -> "
          "%.3f N m (%.1f %%), remaining common-mode %.3f N m (spring torques: fight %.3f, "
          "common-mode %.3f N m)\n",
          name, e, u.edges[e].fight_nm, c.edges[e].fight_nm, 100 * fight, u.edges[e].edge_peak_nm,
          c.edges[e].edge_peak_nm, 100 * peak, c.edges[e].common_nm, c.spring_edges[e].fight_nm,
          c.spring_edges[e].common_nm);
      if (kFightExempt.count({name, e}) == 0) {
        EXPECT_GE(fight, 0.90) << name << " edge " << e;
      }
      EXPECT_GT(peak, 0.0) << name << " edge " << e;
    }
  }
}

// q_m followed in position (equal wind-up): in the springs, the ground truth beside the
// reported torque (DESIGN.md §8), the fight is gone at every edge, the apex and the
// I-profile included. The reference track's third edge has no uncontrolled spring fight
// to reduce (its run starts the edge wound up): there the fight itself must be small.
TEST(Validation, MotorRatioFollowedInPositionRemovesTheSpringFightAtEveryEdge) {
  for (const char* name : kTracks) {
    const TrackRun& u = Cached(name, Drive::kEqual);
    const TrackRun& p = Cached(name, Drive::kExactPosition);
    ASSERT_EQ(u.edges.size(), p.edges.size());
    for (size_t e = 0; e < u.edges.size(); ++e) {
      const EdgeMeasures& us = u.spring_edges[e];
      const EdgeMeasures& ps = p.spring_edges[e];
      std::printf(
          "[q_m in position] %s edge %zu: spring fight %.3f -> %.3f N m, spring edge peak %.3f "
          "-> %.3f N m, spring common-mode %.3f N m; reported fight %.3f -> %.3f N m, edge "
          "peak %.3f N m\n",
          name, e, us.fight_nm, ps.fight_nm, us.edge_peak_nm, ps.edge_peak_nm, ps.common_nm,
          u.edges[e].fight_nm, p.edges[e].fight_nm, p.edges[e].edge_peak_nm);
      if (us.fight_nm > 0.5) {
        EXPECT_GE(Reduction(ps.fight_nm, us.fight_nm), 0.90) << name << " edge " << e;
      } else {
        EXPECT_LT(std::abs(ps.fight_nm), 0.02) << name << " edge " << e;
      }
    }
  }
}

TEST(Validation, EnabledDrivesReportUsableStatusEvenAtTheCurrentLimit) {
  const RobotConfig robot = ShippedRobot();
  Simulator sim(robot, LoadTrack("sim/tracks/concave_90.yaml"), SimOptions{});
  bool limited = false;
  for (int k = 0; !sim.finished() && sim.time_s() < 60.0; ++k) {
    const SensorReadings& s = sim.Step(EqualTargets(robot, 0.01));
    for (int i = 0; i < kNumWheels; ++i) ASSERT_EQ(s.status[i], motor_status::kOperationEnabled);
    if (k % 10 == 0) {
      for (bool b : sim.truth().current_limited) limited = limited || b;
    }
  }
  EXPECT_TRUE(limited) << "equal speeds over a 90° edge reach the current limit";
}

// Table D.1 method on the uncontrolled reference run (net pitch change zero).
TEST(Validation, SlipOnTheUncontrolledReferenceTrackIsBelowHalfAPercent) {
  const RobotConfig robot = ShippedRobot();
  const TrackRun& r = Cached("reference", Drive::kEqual);
  const double slip = Slip(r.run.motor_travel_rad, robot.gear_ratio, robot.geometry.wheel_radius_m,
                           r.run.real_distance_m);
  std::printf("[uncontrolled] reference slip %.3f %% over %.1f mm\n", 100 * slip,
              1e3 * r.run.real_distance_m);
  EXPECT_LT(std::abs(slip), 0.005);
}

TEST(Validation, HalvingTheStepChangesPeakTorquesByLessThanTwoPercent) {
  const Track track = LoadTrack("sim/tracks/reference.yaml");
  const TrackRun& a = Cached("reference", Drive::kEqual);
  const TrackRun b = RunOn(track, Drive::kEqual, 0.00025);
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (size_t e = 0; e < a.edges.size(); ++e) {
    std::printf("edge %zu: peak |tau| %.4f vs %.4f N m, edge peak %.4f vs %.4f N m\n", e,
                a.edges[e].peak_abs_nm, b.edges[e].peak_abs_nm, a.edges[e].edge_peak_nm,
                b.edges[e].edge_peak_nm);
    EXPECT_NEAR(b.edges[e].peak_abs_nm, a.edges[e].peak_abs_nm, 0.02 * a.edges[e].peak_abs_nm);
    EXPECT_NEAR(b.edges[e].edge_peak_nm, a.edges[e].edge_peak_nm, 0.02 * a.edges[e].edge_peak_nm);
  }
}

TEST(Validation, EnergyBalanceClosesWithinOnePercentOnEveryTrack) {
  for (const char* name : kTracks) {
    const EnergyBalance& e = Cached(name, Drive::kEqual).energy;
    EXPECT_LT(std::abs(e.residual_j()), 0.01 * e.in_j)
        << name << ": in " << e.in_j << " J, losses " << e.loss_j() << " J, stored " << e.stored_j
        << " J";
  }
}

}  // namespace
}  // namespace occ::sim
