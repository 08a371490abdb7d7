// The in-process composition (src/compose): the graph's seq/utime flow tick by tick, the
// stages it selects, determinism. Short runs, so the sanitizer build runs them too.
#include "compose/composition.h"

#include <gtest/gtest.h>

namespace occ::compose {
namespace {

constexpr int kTicks = 300;  // 0.6 s at 500 Hz

ComposeConfig Config(const Stages& stages) {
  return LoadComposeConfig(".", "sim/tracks/reference.yaml", stages);
}

TEST(Composition, EveryStageAnswersTheTickWithItsSeqAndUtime) {
  Composition c(Config(Stages{true, ff::Mode::kExact, true, feedback::Mode::kDefault}));
  for (int k = 0; k < kTicks; ++k) {
    const TickRecord& t = c.Step();
    ASSERT_EQ(t.motor_state.seq, k);
    for (int64_t seq : {t.wheel_state.seq, t.plan.seq, t.ff.seq, t.fb.seq, t.motor_cmd.seq}) {
      ASSERT_EQ(seq, t.motor_state.seq) << "tick " << k;
    }
    for (int64_t utime : {t.wheel_state.utime, t.plan.utime, t.ff.utime, t.fb.utime}) {
      ASSERT_EQ(utime, t.motor_state.utime) << "tick " << k;
    }
    ASSERT_EQ(t.ff.stage, "feedforward");
    ASSERT_EQ(t.fb.stage, "feedback");
  }
  EXPECT_EQ(c.simulator().sensors().seq, kTicks);
}

TEST(Composition, UncontrolledRunsThePlanStraightToTheDrivetrain) {
  Composition c(Config(Stages{}));
  TickRecord last;
  for (int k = 0; k < kTicks; ++k) last = c.Step();
  EXPECT_TRUE(last.ff.stage.empty());
  EXPECT_TRUE(last.fb.stage.empty());
  // After the planner's 0.1 m/s² ramp every wheel is commanded the mission's 10 mm/s.
  for (double v : last.plan.speed_m_s) EXPECT_NEAR(v, 0.010, 1e-12);
  EXPECT_GT(last.truth.speed_m_s, 0.005);
}

TEST(Composition, TwoRunsWithTheSameSeedAreIdentical) {
  const ComposeConfig config =
      Config(Stages{false, ff::Mode::kExact, true, feedback::Mode::kDefault});
  Composition a(config), b(config);
  for (int k = 0; k < kTicks; ++k) {
    const TickRecord ta = a.Step();
    const TickRecord& tb = b.Step();
    for (int i = 0; i < kNumWheels; ++i) {
      ASSERT_EQ(ta.motor_cmd.velocity_rad_s[i], tb.motor_cmd.velocity_rad_s[i]) << k;
      ASSERT_EQ(ta.wheel_state.torque_nm[i], tb.wheel_state.torque_nm[i]) << k;
    }
  }
}

TEST(Composition, AnswerThenAdvanceIsOneStep) {
  // The benchmark times Answer() (the stages) apart from Advance() (the physics).
  const ComposeConfig config =
      Config(Stages{true, ff::Mode::kExact, true, feedback::Mode::kDefault});
  Composition a(config), b(config);
  for (int k = 0; k < kTicks; ++k) {
    const TickRecord ta = a.Step();
    const TickRecord tb = b.Answer();
    EXPECT_EQ(b.simulator().sensors().seq, k) << "Answer() must not step the simulator";
    b.Advance();
    ASSERT_EQ(ta.motor_cmd.seq, tb.motor_cmd.seq);
    for (int i = 0; i < kNumWheels; ++i) {
      ASSERT_EQ(ta.motor_cmd.velocity_rad_s[i], tb.motor_cmd.velocity_rad_s[i]) << k;
    }
  }
  EXPECT_EQ(b.simulator().sensors().seq, kTicks);
}

TEST(Composition, TheSimulatedRobotMayDifferFromTheControllersConfig) {
  ComposeConfig config = Config(Stages{});
  config.sim_robot.geometry.wheel_radius_m *= 1.05;
  Composition c(config);
  EXPECT_DOUBLE_EQ(c.simulator().robot().geometry.wheel_radius_m, 0.0315);
  EXPECT_DOUBLE_EQ(c.config().robot.geometry.wheel_radius_m, 0.030);
}

}  // namespace
}  // namespace occ::compose
