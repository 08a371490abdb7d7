// The control-mode table (compose/modes.h) and the rules of the removable measures
// (compose/removable.h) on hand-made edge measures.
#include "compose/modes.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "compose/removable.h"

namespace occ::compose {
namespace {

TEST(ControlModes, EveryGraphLineWiresTheDrivetrainToTheLastStageThatRuns) {
  std::istringstream table(GraphVariablesTable());
  std::string name, ff, ff_mode, fb, fb_mode, fb_input, dt_input;
  size_t lines = 0;
  while (table >> name >> ff >> ff_mode >> fb >> fb_mode >> fb_input >> dt_input) {
    const Stages s = ModeStages(name);
    EXPECT_EQ(ff == "true", s.feedforward) << name;
    EXPECT_EQ(fb == "true", s.feedback) << name;
    EXPECT_EQ(fb_mode == "thesis", s.fb_mode == feedback::Mode::kThesis) << name;
    EXPECT_EQ(fb_input, s.feedforward ? "OCC_WHEEL_FF" : "OCC_WHEEL_PLAN") << name;
    EXPECT_EQ(dt_input, s.feedback ? "OCC_WHEEL_FB" : fb_input) << name;
    ++lines;
  }
  EXPECT_EQ(lines, ControlModes().size());
  EXPECT_FALSE(FindMode("exact_ratio").has_value());
  EXPECT_THROW(ModeStages("none"), std::invalid_argument);
}

sim::EdgeMeasures Edge(double peak_nm, double abs_nm, double fight_nm, double common_nm) {
  sim::EdgeMeasures m;
  m.edge_peak_nm = peak_nm;
  m.peak_abs_nm = abs_nm;
  m.fight_nm = fight_nm;
  m.common_nm = common_nm;
  return m;
}

constexpr JudgeLimits kLimits{0.046, 0.096, 4.0};

TEST(Removable, ReductionIsOfWhatLiesAboveTheFightFreeReference) {
  const sim::EdgeMeasures reference = Edge(0.6, 0.8, 0.1, 0.5);
  const sim::EdgeMeasures none = Edge(2.5, 3.0, 2.1, 0.9);
  const sim::EdgeMeasures run = Edge(1.0, 1.2, 0.3, 0.6);
  const Removable part = RemovablePeak(run, none, reference, kLimits);
  const Removable fight = RemovableFight(run, none, reference, kLimits);
  ASSERT_TRUE(part.reduction && fight.reduction);
  EXPECT_DOUBLE_EQ(*part.reduction, 1.0 - (1.0 - 0.5) / (2.5 - 0.5));
  EXPECT_DOUBLE_EQ(*fight.reduction, 1.0 - (0.3 - 0.1) / (2.1 - 0.1));
  EXPECT_EQ(part.why, NotApplicable::kNo);
}

TEST(Removable, NotApplicableWithinTheMarginOrAtTheCurrentLimit) {
  const sim::EdgeMeasures reference = Edge(0.3, 3.9, 0.05, 0.25);
  const sim::EdgeMeasures run = Edge(0.3, 0.5, 0.05, 0.25);
  const sim::EdgeMeasures near_floor = Edge(0.3, 0.5, 0.12, 0.25);
  EXPECT_EQ(RemovablePeak(run, near_floor, reference, kLimits).why, NotApplicable::kWithinMargin);
  EXPECT_EQ(RemovableFight(run, near_floor, reference, kLimits).why, NotApplicable::kWithinMargin);
  const sim::EdgeMeasures clipped = Edge(3.0, 3.96, 2.0, 0.25);
  const Removable part = RemovablePeak(run, clipped, reference, kLimits);
  EXPECT_FALSE(part.reduction.has_value());
  EXPECT_EQ(part.why, NotApplicable::kCurrentLimit);
  EXPECT_TRUE(RemovableFight(run, clipped, reference, kLimits).reduction.has_value());
  const sim::EdgeMeasures below_limit = Edge(3.0, 3.9, 2.0, 0.25);
  EXPECT_TRUE(RemovablePeak(run, below_limit, reference, kLimits).reduction.has_value());
}

}  // namespace
}  // namespace occ::compose
