// Issue 6's targets for the feedback, on the reference track in the simulator, through
// the in-process composition of the real stages (src/compose): DESIGN.md §8 measures
// (edge peak, fight, slip) for uncontrolled, thesis, default and exact feedforward +
// default, at the track's 10 mm/s, horizontal and on the vertical test ground.
//
// Where a bound here is below the target, the target is not reachable against
// that reference run and src/feedback/README.md ("Results") says why: at the third edge
// the uncontrolled robot is still wound up from the apex, so its edge peak above its own
// baseline is small (0.47 N m horizontal), smaller than the load change the edge adds
// even at the exact motor ratio; driving up the vertical wall, the apex needs the current
// limit at the exact ratio too (common mode). Both are stated beside the absolute peaks.
#include <gtest/gtest.h>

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
  EXPECT_LE(std::abs(fb.slip), 0.001);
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
  }
}

}  // namespace
}  // namespace occ::compose
