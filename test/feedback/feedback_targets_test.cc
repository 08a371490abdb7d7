// Issue 6's targets for the feedback, on the reference track in the simulator, through
// the in-process composition of the real stages (src/compose): docs/DESIGN.md §8 measures
// (edge peak, fight, slip) for uncontrolled, thesis, default and exact feedforward +
// default, at the track's 10 mm/s, horizontal and on the vertical test ground.
//
// Where a bound here is below the target, the target is not reachable against
// that reference run and src/feedback/README.md ("Results") says why: at the third edge
// the uncontrolled robot is still wound up from the apex, so its edge peak above its own
// baseline is small (0.47 N m horizontal), little more than the load change the edge adds
// at equal sharing; driving up the vertical wall, the apex needs the current limit at the
// exact ratio too (common mode). At each such edge the test asserts that only the common
// mode is left: the edge peak within a stated margin of the common-mode floor (the q_m
// drive followed in position from ground truth, sim/physics/measures.h) and the fight at
// the floor of its measure (targets.h, ExpectOnlyCommonModeLeft), and, where the
// uncontrolled run rises above the floor by more than that margin, the reduction
// target on the removable part. The floor itself is checked against the load the springs
// carry, shared equally and read as the drives read current
// (CommonModeFloorIsTheEquallySharedLoadReadThroughTheGear).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "targets.h"

namespace occ::compose {
namespace {

using namespace targets;  // NOLINT: the shared run helpers and track names

// Reduction of the removable part of the edge peak (sim::RemovableReduction) against the
// common-mode floor; fails the test where the uncontrolled run leaves nothing to remove.
double Removable(const RunResult& run, const RunResult& ref, const Reference& floor, int i,
                 const ComposeConfig& c) {
  const std::optional<double> r =
      sim::RemovableReduction(Edge(run, i).edge_peak_nm, Edge(ref, i).edge_peak_nm,
                              floor.edges.at(i).common_nm, CommonModeMargin(c));
  EXPECT_TRUE(r.has_value()) << "edge " << i << ": nothing above the floor to remove";
  return r.value_or(0.0);
}

struct Perturbation {
  double radius_scale = 1.0;
  double angle_error_deg = 0.0;
};

// The simulated robot's wheel radius and the announced angles differ from the controllers'.
Edit Perturbed(const Perturbation& p) {
  return [p](ComposeConfig* c) {
    c->sim_robot.geometry.wheel_radius_m *= p.radius_scale;
    c->announced_angle_error_deg = p.angle_error_deg;
  };
}

TEST(FeedbackTargets, HorizontalDefaultRemovesTheFightAtTheConcaveEdgeAndTheApex) {
  const RunResult none = RunMode(kHorizontal, Uncontrolled());
  const RunResult fb = RunMode(kHorizontal, FbDefault());
  const RunResult thesis = RunMode(kHorizontal, FbThesis());
  for (int i : {kConcave1, kApex}) {
    EXPECT_GE(PeakReduction(fb, none, i), 0.60) << "edge " << i;
    EXPECT_GE(FightReduction(fb, none, i), 0.80) << "edge " << i;
  }
  // Third edge: reached 43 % / 49 % against a wound-up reference (file comment); the
  // absolute peak there drops by 90 %.
  EXPECT_GE(PeakReduction(fb, none, kConcave2), 0.35);
  EXPECT_GE(FightReduction(fb, none, kConcave2), 0.40);
  EXPECT_GE(AbsPeakReduction(fb, none, kConcave2), 0.85);
  // What is left there is the common mode (floor 0.197 N m, edge peak 0.274 N m).
  const ComposeConfig c = LoadComposeConfig(".", kHorizontal, FbDefault());
  const Reference floor = Floor(kHorizontal);
  ExpectOnlyCommonModeLeft(fb, floor, kConcave2, c, "horizontal default");
  EXPECT_GE(Removable(fb, none, floor, kConcave2, c), 0.60);  // 71 %
  EXPECT_LE(std::abs(fb.slip), 0.001);
  // The thesis' rear-only proportional law is weak at the apex (App. C.2, §5.3.2).
  EXPECT_LT(PeakReduction(thesis, none, kApex), 0.5);
  EXPECT_GT(PeakReduction(fb, none, kApex), PeakReduction(thesis, none, kApex) + 0.2);
}

TEST(FeedbackTargets, HorizontalFeedbackOnExactFeedforward) {
  const RunResult none = RunMode(kHorizontal, Uncontrolled());
  const RunResult fffb = RunMode(kHorizontal, FfFb());
  for (int i : {kConcave1, kApex}) {
    EXPECT_GE(PeakReduction(fffb, none, i), 0.75) << "edge " << i;
    EXPECT_GE(FightReduction(fffb, none, i), 0.90) << "edge " << i;
  }
  EXPECT_GE(PeakReduction(fffb, none, kConcave2), 0.45);  // 50 %: file comment
  EXPECT_GE(FightReduction(fffb, none, kConcave2), 0.55);
  EXPECT_GE(AbsPeakReduction(fffb, none, kConcave2), 0.85);
  const ComposeConfig c = LoadComposeConfig(".", kHorizontal, FfFb());
  const Reference floor = Floor(kHorizontal);
  ExpectOnlyCommonModeLeft(fffb, floor, kConcave2, c, "horizontal ff + default");
  EXPECT_GE(Removable(fffb, none, floor, kConcave2, c), 0.75);  // 87 %
  EXPECT_LE(std::abs(fffb.slip), 0.001);
  // What is left at the apex is the common-mode part: the exact-ratio drive keeps it too.
  const std::vector<sim::EdgeMeasures> exact = ExactRatio(kHorizontal);
  EXPECT_LE(Edge(fffb, kApex).edge_peak_nm, 1.05 * exact[kApex].edge_peak_nm);
}

TEST(FeedbackTargets, VerticalDownDefaultMeetsTheTargetsAtEveryEdge) {
  const RunResult none = RunMode(kDown, Uncontrolled());
  const RunResult fb = RunMode(kDown, FbDefault());
  const RunResult fffb = RunMode(kDown, FfFb());
  for (int i : {kConcave1, kApex, kConcave2}) {
    EXPECT_GE(PeakReduction(fb, none, i), 0.60) << "edge " << i;
    EXPECT_GE(FightReduction(fb, none, i), 0.80) << "edge " << i;
    EXPECT_GE(PeakReduction(fffb, none, i), 0.75) << "edge " << i;
  }
  EXPECT_GE(FightReduction(fffb, none, kConcave1), 0.90);
  // ff + default misses the 90 % fight target at the apex (89.9 %: 0.254 of 2.527 N m) and
  // the third edge (87 %: 0.044 of 0.335 N m); there its fight is at the floor of the
  // measure (the fight-free reference reports 0.595 and 0.039 N m). Its edge peaks meet
  // their target.
  const ComposeConfig c = LoadComposeConfig(".", kDown, FfFb());
  const Reference floor = Floor(kDown);
  for (int i : {kApex, kConcave2}) {
    ExpectFightAtItsFloor(fffb, floor, i, c, "vertical down ff + default");
  }
  EXPECT_LE(std::abs(fb.slip), 0.001);
  EXPECT_LE(std::abs(fffb.slip), 0.001);
}

TEST(FeedbackTargets, VerticalUpTheApexPeakIsCommonModeAtTheCurrentLimit) {
  const RunResult none = RunMode(kUp, Uncontrolled());
  const RunResult fb = RunMode(kUp, FbDefault());
  EXPECT_GE(PeakReduction(fb, none, kConcave1), 0.60);
  EXPECT_GE(FightReduction(fb, none, kConcave1), 0.80);
  // Lifting the robot over the apex needs the current limit at the exact ratio too.
  const std::vector<sim::EdgeMeasures> exact = ExactRatio(kUp);
  EXPECT_GE(exact[kApex].edge_peak_nm, 0.95 * Edge(none, kApex).edge_peak_nm);
  EXPECT_GE(FightReduction(fb, none, kApex), 0.60);
  EXPECT_GE(AbsPeakReduction(fb, none, kConcave2), 0.75);
  EXPECT_LE(std::abs(fb.slip), 0.001);
  EXPECT_GE(FightReduction(fb, none, kApex), 0.80);  // 90 %
  // The apex: every run, the fight-free floor included, reaches the current limit
  // (1.74 A = the 4 N m rating), so the uncontrolled run's fight (2.44 N m) cannot show in
  // its edge peak: it rises only 0.16 N m above the floor. What the controllers leave is
  // the common mode. The third edge: the uncontrolled run arrives wound up and its edge
  // peak is within the margin of the floor, so there is nothing to remove.
  const RunResult fffb = RunMode(kUp, FfFb());
  const ComposeConfig c = LoadComposeConfig(".", kUp, FbDefault());
  const Reference floor = Floor(kUp);
  const double limit_nm = c.robot.controller.current_limit_a * c.robot.motor.torque_constant_nm_a *
                          c.robot.gear_ratio * c.robot.gear_efficiency;
  EXPECT_GE(Edge(none, kApex).peak_abs_nm, 0.99 * limit_nm);
  EXPECT_GE(floor.edges[kApex].peak_abs_nm, 0.99 * limit_nm);
  EXPECT_LE(Edge(none, kConcave2).edge_peak_nm,
            floor.edges[kConcave2].common_nm + CommonModeMargin(c));
  for (int i : {kApex, kConcave2}) {
    ExpectOnlyCommonModeLeft(fb, floor, i, c, "vertical up default");
    ExpectOnlyCommonModeLeft(fffb, floor, i, c, "vertical up ff + default");
  }
  EXPECT_GE(PeakReduction(fffb, none, kConcave1), 0.75);
  EXPECT_GE(FightReduction(fffb, none, kConcave1), 0.90);
  EXPECT_LE(std::abs(fffb.slip), 0.001);
}

TEST(FeedbackTargets, FivePercentRadiusAndFiveDegreeAngleErrors) {
  for (double scale : {1.05, 0.95}) {
    const Perturbation p{scale, -5.0};
    const RunResult none = RunMode(kHorizontal, Uncontrolled(), Perturbed(p));
    const RunResult fffb = RunMode(kHorizontal, FfFb(), Perturbed(p));
    for (int i : {kConcave1, kApex}) {
      EXPECT_GE(PeakReduction(fffb, none, i), 0.60) << "radius x" << scale << " edge " << i;
    }
    EXPECT_GE(AbsPeakReduction(fffb, none, kConcave2), 0.60) << "radius x" << scale;
    // The third edge: the common-mode floor of the perturbed robot (its true radius).
    const ComposeConfig c = LoadComposeConfig(".", kHorizontal, FfFb());
    const Reference floor = Floor(kHorizontal, Perturbed(p));
    char what[64];
    std::snprintf(what, sizeof what, "radius x%.2f, angle -5 deg, ff + default", scale);
    ExpectOnlyCommonModeLeft(fffb, floor, kConcave2, c, what);
    EXPECT_GE(Removable(fffb, none, floor, kConcave2, c), 0.60) << what;  // 73 %, 76 %
  }
}

// The common-mode floor (sim/physics/measures.h) from ground truth, without the current:
// the load the springs carry, shared equally between the pairs and read as the drives read
// current (targets.h, EqualShareReading), gives the same common-mode part at every edge,
// on every test ground. Tolerance: the reported torques carry the current noise (its
// extreme, about 4 sigma of one motor, 0.046 N m) and the rotor acceleration and parameter
// spread the rebuild leaves out (6 % of the load). The floor's drive does not fight: its
// spring fight stays under 0.15 N m at every edge (uncontrolled: 2.5-3.3 N m at the
// first two edges).
TEST(FeedbackTargets, CommonModeFloorIsTheEquallySharedLoadReadThroughTheGear) {
  for (const char* track : {kHorizontal, kUp, kDown}) {
    const ComposeConfig c = LoadComposeConfig(".", track, Stages{});
    const Reference floor = Floor(track);
    for (int i : {kConcave1, kApex, kConcave2}) {
      const double reported = floor.edges[i].common_nm;
      const double rebuilt = floor.equal_share[i].common_nm;
      std::printf(
          "%s edge %d: common-mode floor %.3f N m (reported), %.3f N m (equal share of the "
          "spring load, read through the gear); spring fight %.3f N m\n",
          track, i, reported, rebuilt, floor.springs[i].fight_nm);
      EXPECT_NEAR(reported, rebuilt, 4.0 * TorqueNoiseSigma(c.robot) + 0.06 * rebuilt)
          << track << " edge " << i;
      EXPECT_LT(floor.springs[i].fight_nm, 0.15) << track << " edge " << i;
    }
  }
}

// The table of src/feedback/README.md ("Results") and of the closing note.
TEST(FeedbackTargets, ResultsTable) {
  std::printf(
      "| track, edge | uncontrolled edge peak (abs) N m | thesis | default: peak, fight | "
      "ff + default: peak, fight | common-mode floor N m | removable part removed: default, "
      "ff + default |\n");
  for (const char* track : {kHorizontal, kDown, kUp}) {
    const RunResult none = RunMode(track, Uncontrolled(), {}, false);
    const RunResult thesis = RunMode(track, FbThesis(), {}, false);
    const RunResult fb = RunMode(track, FbDefault(), {}, false);
    const RunResult fffb = RunMode(track, FfFb(), {}, false);
    const ComposeConfig c = LoadComposeConfig(".", track, FfFb());
    const Reference floor = Floor(track);
    for (int i : {kConcave1, kApex, kConcave2}) {
      const auto removable = [&](const RunResult& r) {
        const auto x = sim::RemovableReduction(Edge(r, i).edge_peak_nm, Edge(none, i).edge_peak_nm,
                                               floor.edges[i].common_nm, CommonModeMargin(c));
        return x ? std::to_string(static_cast<int>(std::lround(100 * *x))) + " %"
                 : std::string("n/a");
      };
      std::printf(
          "| %s %d | %.3f (%.3f) | %.0f %%, fight %.0f %% | %.0f %%, %.0f %% | %.0f %%, %.0f %% | "
          "%.3f | %s, %s |\n",
          track, i, Edge(none, i).edge_peak_nm, Edge(none, i).peak_abs_nm,
          100 * PeakReduction(thesis, none, i), 100 * FightReduction(thesis, none, i),
          100 * PeakReduction(fb, none, i), 100 * FightReduction(fb, none, i),
          100 * PeakReduction(fffb, none, i), 100 * FightReduction(fffb, none, i),
          floor.edges[i].common_nm, removable(fb).c_str(), removable(fffb).c_str());
    }
    std::printf("| %s slip | %+.3f %% | %+.3f %% | %+.3f %% | %+.3f %% | | |\n", track,
                100 * none.slip, 100 * thesis.slip, 100 * fb.slip, 100 * fffb.slip);
  }
}

}  // namespace
}  // namespace occ::compose
