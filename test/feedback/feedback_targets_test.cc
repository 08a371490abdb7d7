// Issue 6's targets for the feedback, on the reference track in the simulator, through
// the in-process composition of the real stages (src/compose): horizontal, on the vertical
// test ground driving up and down, and with 5 % radius and 5 deg angle errors.
//
// The targets are judged on the measures the physics allows at every edge
// (src/compose/removable.h, docs/DESIGN.md §8): the removable part of the edge peak, above
// the common-mode floor of the fight-free reference (the simulator alone following q_m in
// position from ground truth), and the removable fight, above that reference's fight. The
// same targets hold at every edge and orientation; a reduction is not applicable only
// where the rule of removable.h says so (the uncontrolled run rises less than the margin
// above the reference, or is clipped by the current limit), and the test prints which.
// The figures: docs/results/feedback.md (occ_feedback_results).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "targets.h"

namespace occ::compose {
namespace {

using namespace targets;  // NOLINT: the shared run helpers and track names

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

// The targets for one mode: the share of the removable part of the edge peak and
// of the removable fight that it must remove.
struct Target {
  double part = 0.0, fight = 0.0;
};
constexpr Target kFeedback{0.60, 0.80}, kFeedforwardFeedback{0.75, 0.90}, kPerturbed{0.60, 0.60};

void ExpectRemoves(const Removable& r, double target, const std::string& what) {
  if (!r.reduction) {
    std::printf("%s: n/a (%s)\n", what.c_str(), ToString(r.why));
    return;
  }
  std::printf("%s: %.1f %% (target %.0f %%)\n", what.c_str(), 100 * *r.reduction, 100 * target);
  EXPECT_GE(*r.reduction, target) << what;
}

// `run` meets `target` at every edge of the ground, against the uncontrolled run and the
// fight-free reference on the same (edited) robot and track.
void ExpectTargetsAtEveryEdge(const std::string& track, const Stages& stages, Target target,
                              const Edit& edit = {}, const std::string& label = "") {
  const RunResult none = RunMode(track, Uncontrolled(), edit);
  const RunResult run = RunMode(track, stages, edit);
  const Reference floor = Floor(track, edit);
  const JudgeLimits limits = LimitsOf(LoadComposeConfig(".", track, stages));
  ASSERT_EQ(floor.edges.size(), run.edges.size());
  for (size_t i = 0; i < floor.edges.size(); ++i) {
    const std::string what = track + label + " edge " + std::to_string(i);
    const sim::EdgeMeasures& u = Edge(none, i);
    ExpectRemoves(RemovablePeak(Edge(run, i), u, floor.edges[i], limits), target.part,
                  what + ", removable part of the edge peak");
    ExpectRemoves(RemovableFight(Edge(run, i), u, floor.edges[i], limits), target.fight,
                  what + ", removable fight");
  }
  EXPECT_LE(std::abs(run.slip), 0.001) << track;
}

TEST(FeedbackTargets, DefaultFeedbackMeetsItsTargetsAtEveryEdgeAndOrientation) {
  for (const char* track : {kHorizontal, kDown, kUp}) {
    ExpectTargetsAtEveryEdge(track, FbDefault(), kFeedback);
  }
}

TEST(FeedbackTargets, FeedbackOnExactFeedforwardMeetsItsTargetsAtEveryEdgeAndOrientation) {
  for (const char* track : {kHorizontal, kDown, kUp}) {
    ExpectTargetsAtEveryEdge(track, FfFb(), kFeedforwardFeedback);
  }
}

TEST(FeedbackTargets, FivePercentRadiusAndFiveDegreeAngleErrors) {
  for (double scale : {1.05, 0.95}) {
    char label[48];
    std::snprintf(label, sizeof label, ", radius x%.2f, angle -5 deg", scale);
    ExpectTargetsAtEveryEdge(kHorizontal, FfFb(), kPerturbed, Perturbed({scale, -5.0}), label);
  }
}

// The thesis' rear-only proportional law is weak at the apex (App. C.2, §5.3.2).
TEST(FeedbackTargets, ThesisRearOnlyLawIsWeakAtTheApex) {
  const RunResult none = RunMode(kHorizontal, Uncontrolled());
  const RunResult fb = RunMode(kHorizontal, FbDefault());
  const RunResult thesis = RunMode(kHorizontal, FbThesis());
  EXPECT_LT(PeakReduction(thesis, none, kApex), 0.5);
  EXPECT_GT(PeakReduction(fb, none, kApex), PeakReduction(thesis, none, kApex) + 0.2);
}

// What is left at the apex is the common-mode part: the exact-ratio drive keeps it too.
TEST(FeedbackTargets, HorizontalApexPeakLeftIsTheExactRatiosPeak) {
  const RunResult fffb = RunMode(kHorizontal, FfFb());
  const std::vector<sim::EdgeMeasures> exact = ExactRatio(kHorizontal);
  EXPECT_LE(Edge(fffb, kApex).edge_peak_nm, 1.05 * exact[kApex].edge_peak_nm);
}

// Driving up the wall, lifting the robot over the apex needs the current limit at the exact
// ratio and in the fight-free reference too: the uncontrolled run's fight cannot show in
// its edge peak, which removable.h then calls not applicable (current limit).
TEST(FeedbackTargets, VerticalUpTheApexNeedsTheCurrentLimitWithoutAFight) {
  const RunResult none = RunMode(kUp, Uncontrolled());
  const ComposeConfig c = LoadComposeConfig(".", kUp, FbDefault());
  const JudgeLimits limits = LimitsOf(c);
  const Reference floor = Floor(kUp);
  const std::vector<sim::EdgeMeasures> exact = ExactRatio(kUp);
  EXPECT_GE(exact[kApex].edge_peak_nm, 0.95 * Edge(none, kApex).edge_peak_nm);
  EXPECT_GE(Edge(none, kApex).peak_abs_nm, limits.current_limit_nm - limits.noise_nm);
  EXPECT_GE(floor.edges[kApex].peak_abs_nm, limits.current_limit_nm - limits.noise_nm);
  const RunResult fb = RunMode(kUp, FbDefault());
  EXPECT_EQ(RemovablePeak(Edge(fb, kApex), Edge(none, kApex), floor.edges[kApex], limits).why,
            NotApplicable::kCurrentLimit);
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
      EXPECT_NEAR(reported, rebuilt, LimitsOf(c).noise_nm + 0.06 * rebuilt)
          << track << " edge " << i;
      EXPECT_LT(floor.springs[i].fight_nm, 0.15) << track << " edge " << i;
    }
  }
}

}  // namespace
}  // namespace occ::compose
