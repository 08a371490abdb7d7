// Validation over whole tracks (issue 4's list): edge peaks, exact-ratio fight
// reduction (speed and position following), slip, step halving, energy balance,
// crossing at the 4 N m rating.
#include <gtest/gtest.h>

#include <array>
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
// (docs/DESIGN.md §8: >= 90 % fight reduction); what remains of the edge peak is common-mode.
// Printed for every edge of every track, with the remaining edge peak and common-mode
// part. Asserted where the physics allows it on the §8 (current-based) measure; three
// edges miss it for reasons measured in docs/results/sim.md ("Validation 4"):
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
// reported torque (docs/DESIGN.md §8), the fight is gone at every edge, the apex and the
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

// ---- The reported wheel torque rebuilt from ground truth (docs/results/sim.md "Validation 4") --

// A run on the reference track with its truth and the term-by-term rebuild of every
// tick's reported torque (DecomposeReportedTorque), at the validation runs' 500 Hz tick.
struct DecomposedRun {
  RunResult run;
  std::array<std::vector<MeasureSample>, kNumTorqueTerms> terms;
  std::vector<EdgeSpan> edges;
  double current_noise_nm = 0.0;  // one sigma of a reported wheel torque's noise
  double count_step_nm = 0.0;     // the drive's current step per encoder count (below)
};

DecomposedRun RunDecomposed(const std::string& track, Drive drive, bool sensor_noise) {
  const RobotConfig robot = ShippedRobot();
  SimOptions o;
  o.sensor_noise = sensor_noise;
  Simulator sim(robot, LoadTrack("sim/tracks/" + track + ".yaml"), o);
  DecomposedRun out;
  out.run = RunTrack(&sim, drive, sim.track().drive_speed_m_s, 300.0, /*keep_truth=*/true);
  out.terms = DecomposeReportedTorque(sim, out.run);
  out.edges = CornerEdges(sim.path(), robot.geometry.wheel_distance_m);
  const double reading =
      robot.motor.torque_constant_nm_a * robot.gear_ratio * robot.gear_efficiency;
  out.current_noise_nm = robot.current_noise_a * reading;
  // What a 500 Hz tick cannot resolve: between two readings the drive's PI runs four
  // times, and one encoder count more or less in a controller period moves its filtered
  // speed estimate by (2 pi / counts) / T_c * (1 - exp(-T_c / tau_f)), the voltage by kp
  // times that and the current by that over R: a current step the rotor takes up as
  // acceleration within the tick, invisible to central differences over ticks.
  const DriveControllerParams& c = robot.controller;
  const double period_s = 1.0 / c.rate_hz;
  const double count_rad_s = 2.0 * M_PI / robot.encoder_counts_per_rev / period_s;
  const double filtered = count_rad_s * (1.0 - std::exp(-period_s / c.speed_filter_s));
  out.count_step_nm = c.kp_v_s_rad * filtered / robot.motor.resistance_ohm * reading;
  return out;
}

struct Residual {
  double rms_nm = 0.0, within_step = 0.0;  // fraction of readings within count_step_nm
  std::array<double, kNumWheels> mean_nm{};
};

// Reported minus rebuilt over every tick after the start-up (the drives bring the rotors
// from rest within a few ms, faster than the tick).
Residual ResidualOf(const DecomposedRun& r) {
  Residual out;
  const std::vector<MeasureSample>& full = r.terms[kRotorAcceleration];
  double sum2 = 0.0;
  size_t n = 0, within = 0, ticks = 0;
  for (size_t k = 0; k < full.size(); ++k) {
    if (full[k].time_s < 0.1) continue;
    ++ticks;
    for (int i = 0; i < kNumWheels; ++i) {
      const double d = r.run.samples[k].wheel_torque_nm[i] - full[k].wheel_torque_nm[i];
      sum2 += d * d;
      out.mean_nm[i] += d;
      within += std::abs(d) <= r.count_step_nm ? 1 : 0;
      ++n;
    }
  }
  for (double& m : out.mean_nm) m /= double(ticks);
  out.rms_nm = std::sqrt(sum2 / double(n));
  out.within_step = double(within) / double(n);
  return out;
}

// An independent check of the simulator's torque reporting: the current-based wheel
// torque (docs/DESIGN.md §8) rebuilt from the spring torques, the true motor motion and the
// motor equation, never from the current. Without current noise the two differ only by
// what the tick cannot resolve: no bias per motor (a missing or wrong term, e.g. the
// viscous friction's ~0.015 N m, would show), an rms within half the drive's
// per-encoder-count current step and at least 99.9 % of the readings within one step
// (the rest: where the front motors stop and reverse at the apex, the gear's power-
// direction blend and the Coulomb friction switch within less than a tick).
// With the noise, the residual's rms is that of the noise and the tick's part combined.
TEST(Validation, RebuiltWheelTorqueMatchesTheReportedTorqueTickByTick) {
  for (Drive d : {Drive::kEqual, Drive::kExactRatio, Drive::kExactPosition}) {
    const DecomposedRun clean = RunDecomposed("reference", d, /*sensor_noise=*/false);
    const DecomposedRun noisy = RunDecomposed("reference", d, /*sensor_noise=*/true);
    const Residual rc = ResidualOf(clean), rn = ResidualOf(noisy);
    std::printf(
        "[rebuild] reference, drive %d: reported - rebuilt rms %.4f N m without current noise "
        "(%.2f %% within the %.4f N m count step), %.4f N m with it (noise %.4f N m); mean "
        "per motor %.4f %.4f %.4f %.4f N m\n",
        static_cast<int>(d), rc.rms_nm, 100 * rc.within_step, clean.count_step_nm, rn.rms_nm,
        clean.current_noise_nm, rc.mean_nm[0], rc.mean_nm[1], rc.mean_nm[2], rc.mean_nm[3]);
    for (int i = 0; i < kNumWheels; ++i) EXPECT_LT(std::abs(rc.mean_nm[i]), 0.002) << i;
    EXPECT_LT(rc.rms_nm, 0.5 * clean.count_step_nm);
    EXPECT_GE(rc.within_step, 0.999);
    const double combined = std::hypot(rc.rms_nm, clean.current_noise_nm);
    EXPECT_NEAR(rn.rms_nm, combined, 0.05 * combined);
  }
}

// No drive here reads the currents, so the runs with and without current noise move
// alike and their difference is the noise alone. On the reference track's third edge
// the uncontrolled run arrives wound up, and 90 % of its small fight is below what the
// 5 mA noise alone gives the §8 fight measure over that window and baseline.
TEST(Validation, CurrentNoiseAloneExceedsTheThirdReferenceEdgesNinetyPercentBound) {
  const DecomposedRun clean = RunDecomposed("reference", Drive::kExactPosition, false);
  const DecomposedRun noisy = RunDecomposed("reference", Drive::kExactPosition, true);
  ASSERT_EQ(clean.run.samples.size(), noisy.run.samples.size());
  std::vector<MeasureSample> noise = noisy.run.samples;
  for (size_t k = 0; k < noise.size(); ++k) {
    ASSERT_EQ(clean.run.truths[k].spring_torque_nm, noisy.run.truths[k].spring_torque_nm);
    for (int i = 0; i < kNumWheels; ++i) {
      noise[k].wheel_torque_nm[i] -= clean.run.samples[k].wheel_torque_nm[i];
    }
  }
  const EdgeSpan& third = clean.edges[2];
  const auto m = MeasureEdge(noise, {third.begin_s_m, third.end_s_m});
  ASSERT_TRUE(m.has_value());
  const double uncontrolled = Cached("reference", Drive::kEqual).edges[2].fight_nm;
  std::printf(
      "[noise] reference third edge: fight of the current noise alone %.3f N m; 90 %% of the "
      "uncontrolled fight %.3f N m needs <= %.3f N m\n",
      m->fight_nm, uncontrolled, 0.1 * uncontrolled);
  EXPECT_GT(m->fight_nm, 0.1 * uncontrolled);
}

// The fight of each partial sum at the reference apex (the README's decomposition):
// followed in position the springs hardly fight (<= 10 % of the uncontrolled run's spring
// fight), and each term of the current-based reading adds to the reported fight: the
// back-driven gear's eta^2, the motor friction, the rotor acceleration. Followed in speed
// the springs do fight, and the eta^2 reading hides part of it. In both, the full rebuild
// gives the reported fight within one encoder-count current step.
TEST(Validation, ApexFightOfTheReportedTorqueIsTheSpringFightPlusTheReadingsTerms) {
  const DecomposedRun u = RunDecomposed("reference", Drive::kEqual, true);
  const DecomposedRun s = RunDecomposed("reference", Drive::kExactRatio, true);
  const DecomposedRun p = RunDecomposed("reference", Drive::kExactPosition, true);
  const EdgeFeature apex{u.edges[1].begin_s_m, u.edges[1].end_s_m};
  auto fights = [&](const DecomposedRun& r) {
    std::array<double, kNumTorqueTerms + 1> f{};
    for (int t = 0; t < kNumTorqueTerms; ++t) f[t] = MeasureEdge(r.terms[t], apex)->fight_nm;
    f[kNumTorqueTerms] = MeasureEdge(r.run.samples, apex)->fight_nm;
    return f;
  };
  const auto fu = fights(u), fs = fights(s), fp = fights(p);
  for (const auto& [name, f] : {std::pair{"equal", fu}, {"exact", fs}, {"exact-position", fp}}) {
    std::printf("[rebuild] reference apex, %s: fight", name);
    for (int t = 0; t < kNumTorqueTerms; ++t) std::printf(" %s %.3f", TorqueTermName(t), f[t]);
    std::printf(", reported %.3f N m\n", f[kNumTorqueTerms]);
  }
  EXPECT_LE(fp[kSpringTerm], 0.10 * fu[kSpringTerm]);
  EXPECT_GT(fs[kSpringTerm], fp[kSpringTerm]);
  EXPECT_GT(fp[kEfficiencyDirection], fp[kSpringTerm]);
  EXPECT_GT(fp[kMotorFriction], fp[kNominalReading]);
  EXPECT_GT(fp[kRotorAcceleration], fp[kMotorFriction]);
  EXPECT_LT(fs[kEfficiencyDirection], fs[kSpringTerm]);
  EXPECT_GT(fs[kRotorAcceleration], fs[kEfficiencyDirection]);
  for (const auto& f : {fu, fs, fp}) {
    EXPECT_NEAR(f[kRotorAcceleration], f[kNumTorqueTerms], p.count_step_nm);
  }
}

// ---- end of the rebuild tests ---------------------------------------------------------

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
  const double slip = Slip(
      drivetrain::MotorTravelToWheel(r.run.motor_travel_rad, drivetrain::ModelFromRobot(robot)),
      robot.geometry.wheel_radius_m, r.run.real_distance_m);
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
