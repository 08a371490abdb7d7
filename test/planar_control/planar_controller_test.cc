// Planar control laws: skid-steer mapping, ramps, deadman, stale commands, rejection.
#include "planar_control/planar_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/config.h"

namespace occ::planar {
namespace {

constexpr double kWf = 0.160;
constexpr double kWb = 0.110;
constexpr int64_t kTickUs = 2000;  // 500 Hz
constexpr double kDt = 1e-6 * kTickUs;

PlanarConfig Config() {
  PlanarConfig c;
  c.w_front_m = kWf;
  c.w_rear_m = kWb;
  return c;
}

TeleopCommand Cmd(double v, double w, bool deadman = true) {
  TeleopCommand c;
  c.linear_speed_m_s = v;
  c.angular_speed_rad_s = w;
  c.deadman = deadman;
  return c;
}

// Steps `n` ticks from tick index `*k`, returning the last output.
PlanarOutput RunTicks(PlanarController& pc, int64_t* k, int n) {
  PlanarOutput out;
  for (int i = 0; i < n; ++i) out = pc.Step((*k)++ * kTickUs, kDt);
  return out;
}

TEST(SkidSteer, StraightDriveGivesEveryWheelTheBodySpeed) {
  const auto s = SkidSteer({0.02, 0.0}, kWf, kWb);
  for (double v : s) EXPECT_DOUBLE_EQ(v, 0.02);
}

TEST(SkidSteer, TurningLeftSlowsLeftWheelsAndSpeedsUpRightWheels) {
  const auto s = SkidSteer({0.02, 0.1}, kWf, kWb);
  EXPECT_DOUBLE_EQ(s[kFrontLeft], 0.02 - 0.1 * kWf);
  EXPECT_DOUBLE_EQ(s[kFrontRight], 0.02 + 0.1 * kWf);
  EXPECT_DOUBLE_EQ(s[kRearRight], 0.02 + 0.1 * kWb);
  EXPECT_DOUBLE_EQ(s[kRearLeft], 0.02 - 0.1 * kWb);
}

TEST(SkidSteer, TurnOnTheSpotUsesFrontTrackForFrontAndRearTrackForRearWheels) {
  const auto s = SkidSteer({0.0, -0.5}, kWf, kWb);  // turn right
  EXPECT_DOUBLE_EQ(s[kFrontLeft], 0.08);
  EXPECT_DOUBLE_EQ(s[kFrontRight], -0.08);
  EXPECT_DOUBLE_EQ(s[kRearRight], -0.055);
  EXPECT_DOUBLE_EQ(s[kRearLeft], 0.055);
  // Each pair is symmetric about zero: no net forward motion.
  EXPECT_DOUBLE_EQ(s[kFrontLeft] + s[kFrontRight], 0.0);
  EXPECT_DOUBLE_EQ(s[kRearLeft] + s[kRearRight], 0.0);
}

TEST(LimitWheelSpeed, FastCommandIsScaledAsAWholeKeepingTheTurningRadius) {
  const BodySpeed in{0.08, 0.5};  // front-right wheel would need 0.08 + 0.08 = 0.16 m/s
  const BodySpeed out = LimitWheelSpeed(in, kWf, kWb, 0.10);
  EXPECT_NEAR(out.linear_m_s / out.angular_rad_s, in.linear_m_s / in.angular_rad_s, 1e-12);
  const auto s = SkidSteer(out, kWf, kWb);
  double peak = 0.0;
  for (double v : s) peak = std::max(peak, std::abs(v));
  EXPECT_NEAR(peak, 0.10, 1e-12);
  const BodySpeed slow{0.02, 0.1};
  EXPECT_EQ(LimitWheelSpeed(slow, kWf, kWb, 0.10).linear_m_s, 0.02);
  EXPECT_EQ(LimitWheelSpeed(slow, kWf, kWb, 0.10).angular_rad_s, 0.1);
}

TEST(PlanarController, TurnOnTheSpotAtMaxRateIsCappedAtTheWheelLimit) {
  PlanarConfig cfg = Config();
  cfg.teleop_timeout_s = 0.0;
  PlanarController pc(cfg);
  ASSERT_TRUE(pc.SetCommand(Cmd(0.0, 1.0), 0));
  int64_t k = 0;
  const PlanarOutput out = RunTicks(pc, &k, 1000);  // 2 s: ramped to the limit
  EXPECT_NEAR(out.speed_m_s[kFrontRight], 0.10, 1e-12);
  EXPECT_NEAR(out.body.angular_rad_s, 0.10 / kWf, 1e-12);
}

TEST(RateLimit, MovesAtMostRateTimesDtAndStopsAtTarget) {
  EXPECT_DOUBLE_EQ(RateLimit(0.0, 1.0, 0.1, 0.5), 0.05);
  EXPECT_DOUBLE_EQ(RateLimit(0.0, -1.0, 0.1, 0.5), -0.05);
  EXPECT_DOUBLE_EQ(RateLimit(0.99, 1.0, 0.1, 0.5), 1.0);
}

TEST(PlanarController, NoCommandYetMeansStandstillAndDisabled) {
  PlanarController pc(Config());
  int64_t k = 0;
  const PlanarOutput out = RunTicks(pc, &k, 10);
  EXPECT_EQ(out.state, CommandState::kNone);
  EXPECT_FALSE(out.enable);
  for (double v : out.speed_m_s) EXPECT_EQ(v, 0.0);
}

TEST(PlanarController, LinearSpeedRampsAtTheAccelerationLimit) {
  const PlanarConfig cfg = Config();
  PlanarController pc(cfg);
  ASSERT_TRUE(pc.SetCommand(Cmd(0.02, 0.0), 0));
  int64_t k = 0;
  double prev = 0.0;
  // 0.02 m/s at 0.1 m/s^2 takes 0.2 s = 100 ticks.
  for (int i = 0; i < 99; ++i) {
    const PlanarOutput out = pc.Step(k++ * kTickUs, kDt);
    EXPECT_LE(out.body.linear_m_s - prev, cfg.linear_accel_m_s2 * kDt + 1e-12);
    EXPECT_LT(out.body.linear_m_s, 0.02);
    prev = out.body.linear_m_s;
  }
  const PlanarOutput out = RunTicks(pc, &k, 2);
  EXPECT_DOUBLE_EQ(out.body.linear_m_s, 0.02);
  EXPECT_TRUE(out.enable);
}

TEST(PlanarController, AngularSpeedRampsAtItsOwnLimit) {
  const PlanarConfig cfg = Config();
  PlanarController pc(cfg);
  ASSERT_TRUE(pc.SetCommand(Cmd(0.0, 0.5), 0));
  int64_t k = 0;
  const PlanarOutput out = RunTicks(pc, &k, 100);  // 0.2 s at 1 rad/s^2
  EXPECT_NEAR(out.body.angular_rad_s, 0.2, 1e-9);
  EXPECT_NEAR(out.speed_m_s[kFrontRight], 0.2 * kWf, 1e-9);
}

TEST(PlanarController, DeadmanReleaseRampsToZeroAtStopDecelerationThenDisables) {
  const PlanarConfig cfg = Config();
  PlanarController pc(cfg);
  ASSERT_TRUE(pc.SetCommand(Cmd(0.04, 0.0), 0));
  int64_t k = 0;
  RunTicks(pc, &k, 250);  // 0.5 s: at speed
  ASSERT_TRUE(pc.SetCommand(Cmd(0.04, 0.0, false), k * kTickUs));
  PlanarOutput out = pc.Step(k++ * kTickUs, kDt);
  EXPECT_EQ(out.state, CommandState::kDeadmanReleased);
  EXPECT_NEAR(out.body.linear_m_s, 0.04 - cfg.stop_linear_decel_m_s2 * kDt, 1e-12);
  EXPECT_TRUE(out.enable);  // still ramping down
  // 0.04 m/s at 0.2 m/s^2: 0.2 s = 100 ticks.
  out = RunTicks(pc, &k, 100);
  EXPECT_EQ(out.body.linear_m_s, 0.0);
  EXPECT_FALSE(out.enable);
}

TEST(PlanarController, CommandOlderThanTimeoutInTickTimeGoesStaleAndRampsToZero) {
  PlanarConfig cfg = Config();
  cfg.teleop_timeout_s = 0.5;
  PlanarController pc(cfg);
  ASSERT_TRUE(pc.SetCommand(Cmd(0.02, 0.0), 0));
  int64_t k = 0;
  // Ticks 0..250 are within 0.5 s of the arrival at tick time 0.
  PlanarOutput out = RunTicks(pc, &k, 251);
  EXPECT_EQ(out.state, CommandState::kActive);
  EXPECT_DOUBLE_EQ(out.body.linear_m_s, 0.02);
  out = pc.Step(k++ * kTickUs, kDt);  // 502 ms
  EXPECT_EQ(out.state, CommandState::kStale);
  EXPECT_LT(out.body.linear_m_s, 0.02);
  out = RunTicks(pc, &k, 50);  // 0.02 m/s at 0.2 m/s^2 = 0.1 s
  EXPECT_EQ(out.body.linear_m_s, 0.0);
  EXPECT_FALSE(out.enable);
}

TEST(PlanarController, FreshCommandAfterStaleResumes) {
  PlanarController pc(Config());
  ASSERT_TRUE(pc.SetCommand(Cmd(0.02, 0.0), 0));
  int64_t k = 0;
  ASSERT_EQ(RunTicks(pc, &k, 400).state, CommandState::kStale);
  ASSERT_TRUE(pc.SetCommand(Cmd(0.02, 0.0), k * kTickUs));
  EXPECT_EQ(RunTicks(pc, &k, 200).state, CommandState::kActive);
}

TEST(PlanarController, ZeroTimeoutNeverGoesStale) {
  PlanarConfig cfg = Config();
  cfg.teleop_timeout_s = 0.0;
  PlanarController pc(cfg);
  ASSERT_TRUE(pc.SetCommand(Cmd(0.02, 0.0), 0));
  int64_t k = 0;
  const PlanarOutput out = RunTicks(pc, &k, 5000);  // 10 s
  EXPECT_EQ(out.state, CommandState::kActive);
  EXPECT_DOUBLE_EQ(out.body.linear_m_s, 0.02);
}

TEST(PlanarController, CommandBeforeFirstTickIsStampedByThatTick) {
  PlanarController pc(Config());
  ASSERT_TRUE(pc.SetCommand(Cmd(0.02, 0.0), -1));
  const int64_t start = 1000000000;  // tick clock far from zero
  PlanarOutput out = pc.Step(start, 0.0);
  EXPECT_EQ(out.state, CommandState::kActive);
  out = pc.Step(start + 400000, kDt);
  EXPECT_EQ(out.state, CommandState::kActive);
}

TEST(PlanarController, NonFiniteAndOutOfRangeCommandsAreRejectedAndPreviousKept) {
  const PlanarConfig cfg = Config();
  PlanarController pc(cfg);
  ASSERT_TRUE(pc.SetCommand(Cmd(0.02, 0.0), 0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(pc.SetCommand(Cmd(nan, 0.0), 0));
  EXPECT_FALSE(pc.SetCommand(Cmd(0.0, std::numeric_limits<double>::infinity()), 0));
  EXPECT_FALSE(pc.SetCommand(Cmd(cfg.max_linear_speed_m_s * 1.01, 0.0), 0));
  EXPECT_FALSE(pc.SetCommand(Cmd(0.0, -cfg.max_angular_speed_rad_s * 1.01), 0));
  int64_t k = 0;
  const PlanarOutput out = RunTicks(pc, &k, 200);
  EXPECT_DOUBLE_EQ(out.body.linear_m_s, 0.02);
  for (double v : out.speed_m_s) EXPECT_TRUE(std::isfinite(v));
}

TEST(PlanarController, LongTickGapIsClampedToMaxStep) {
  const PlanarConfig cfg = Config();
  PlanarController pc(cfg);
  ASSERT_TRUE(pc.SetCommand(Cmd(0.05, 0.0), 0));
  const PlanarOutput out = pc.Step(100000, 0.1);
  EXPECT_NEAR(out.body.linear_m_s, cfg.linear_accel_m_s2 * cfg.max_step_s, 1e-12);
}

TEST(PlanarConfig, ShippedConfigLoadsWithRobotGeometry) {
  RobotConfig robot;
  robot.geometry.w_front_m = 0.2;
  const PlanarConfig c = LoadPlanarConfig("config/planar_control.yaml", robot);
  EXPECT_DOUBLE_EQ(c.w_front_m, 0.2);
  EXPECT_DOUBLE_EQ(c.teleop_timeout_s, 0.5);
}

TEST(PlanarConfig, NegativeTimeoutIsRejectedNamingTheKey) {
  const std::string yaml =
      "max_linear_speed_m_s: 0.1\nmax_angular_speed_rad_s: 1\nlinear_accel_m_s2: 0.1\n"
      "angular_accel_rad_s2: 1\nstop_linear_decel_m_s2: 0.2\nstop_angular_decel_rad_s2: 2\n"
      "teleop_timeout_s: -1\n";
  try {
    ParsePlanarConfig(yaml, "bad.yaml", RobotConfig{});
    FAIL() << "accepted a negative timeout";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml: teleop_timeout_s"), std::string::npos)
        << e.what();
  }
}

TEST(PlanarConfig, UnknownKeyIsRejected) {
  const std::string yaml =
      "max_linear_speed_m_s: 0.1\nmax_angular_speed_rad_s: 1\nlinear_accel_m_s2: 0.1\n"
      "angular_accel_rad_s2: 1\nstop_linear_decel_m_s2: 0.2\nstop_angular_decel_rad_s2: 2\n"
      "teleop_timeout_s: 0.5\nteleop_timout_s: 1\n";
  EXPECT_THROW(ParsePlanarConfig(yaml, "bad.yaml", RobotConfig{}), ConfigError);
}

}  // namespace
}  // namespace occ::planar
