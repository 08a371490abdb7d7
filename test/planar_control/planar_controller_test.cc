// Planar control laws: skid-steer mapping, ramps, deadman, stale commands, rejection, new
// tick epochs.
#include "planar_control/planar_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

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
  int64_t k = 0;
  for (; k < 250; ++k) {  // 0.5 s of commands on every tick: at speed
    ASSERT_TRUE(pc.SetCommand(Cmd(0.04, 0.0), k * kTickUs));
    pc.Step(k * kTickUs, kDt);
  }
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

TEST(PlanarController, StopRampEndsByTheTimeoutInTickTimeThenTheCommandIsStale) {
  PlanarConfig cfg = Config();
  cfg.teleop_timeout_s = 0.5;
  PlanarController pc(cfg);
  ASSERT_TRUE(pc.SetCommand(Cmd(0.02, 0.0), 0));
  int64_t k = 0;
  // 0.02 m/s at 0.2 m/s^2 needs 0.1 s: ticks 0..200 (age <= 0.4 s) track the command.
  PlanarOutput out = RunTicks(pc, &k, 201);
  EXPECT_EQ(out.state, CommandState::kActive);
  EXPECT_DOUBLE_EQ(out.body.linear_m_s, 0.02);
  out = pc.Step(k++ * kTickUs, kDt);  // 402 ms: the ramp starts
  EXPECT_EQ(out.state, CommandState::kGoingStale);
  EXPECT_NEAR(out.body.linear_m_s, 0.02 - cfg.stop_linear_decel_m_s2 * kDt, 1e-12);
  out = RunTicks(pc, &k, 48);  // 498 ms
  EXPECT_GT(out.body.linear_m_s, 0.0);
  out = pc.Step(k++ * kTickUs, kDt);  // 500 ms: not stale yet, already zero
  EXPECT_EQ(out.state, CommandState::kGoingStale);
  EXPECT_EQ(out.body.linear_m_s, 0.0);
  EXPECT_FALSE(out.enable);
  out = pc.Step(k++ * kTickUs, kDt);  // 502 ms
  EXPECT_EQ(out.state, CommandState::kStale);
  EXPECT_EQ(out.body.linear_m_s, 0.0);
  EXPECT_FALSE(out.enable);
}

// A source that publishes every tick (a tick-clock mission) until `last_tick`, then dies;
// returns the outputs of ticks last_tick + 1 ... last_tick + n.
std::vector<PlanarOutput> DriveThenDie(PlanarController& pc, const TeleopCommand& cmd,
                                       int64_t last_tick, int n) {
  for (int64_t k = 0; k <= last_tick; ++k) {
    EXPECT_TRUE(pc.SetCommand(cmd, k * kTickUs));
    pc.Step(k * kTickUs, kDt);
  }
  std::vector<PlanarOutput> outs;
  for (int64_t k = last_tick + 1; k <= last_tick + n; ++k)
    outs.push_back(pc.Step(k * kTickUs, kDt));
  return outs;
}

TEST(PlanarController, PlanIsZeroNoLaterThanTheTickWhereTheAgeEqualsTheTimeout) {
  PlanarConfig cfg = Config();
  cfg.teleop_timeout_s = 0.5;
  constexpr int kTimeoutTicks = 250;
  // (v, omega) commands; the speeds they reach are wheel-limited (LimitWheelSpeed).
  const std::vector<std::pair<double, double>> cmds = {
      {0.02, 0.0}, {-0.04, 0.0}, {0.09, 0.0}, {0.1, 0.0}, {0.0, 0.5}, {0.04, -0.3}, {0.03, 0.6}};
  for (const auto& [v, w] : cmds) {
    SCOPED_TRACE(testing::Message() << "v=" << v << " omega=" << w);
    PlanarController pc(cfg);
    const int64_t last = 1500;  // 3 s of commands: at speed
    const std::vector<PlanarOutput> outs = DriveThenDie(pc, Cmd(v, w), last, kTimeoutTicks + 50);
    const BodySpeed steady = LimitWheelSpeed({v, w}, kWf, kWb, cfg.max_wheel_speed_m_s);
    const double ramp_s =
        StopRampSeconds(steady, cfg.stop_linear_decel_m_s2, cfg.stop_angular_decel_rad_s2);
    ASSERT_LE(ramp_s, cfg.teleop_timeout_s + 1e-12);
    BodySpeed prev = steady;
    for (size_t i = 0; i < outs.size(); ++i) {
      const PlanarOutput& out = outs[i];
      const double age_s = kDt * static_cast<double>(i + 1);
      SCOPED_TRACE(testing::Message() << "age " << age_s << " s");
      EXPECT_NEAR(out.command_age_s, age_s, 1e-12);
      if (age_s <= cfg.teleop_timeout_s - ramp_s + 1e-9) {  // the ramp need not start yet
        EXPECT_EQ(out.state, CommandState::kActive);
        EXPECT_DOUBLE_EQ(out.body.linear_m_s, steady.linear_m_s);
        EXPECT_DOUBLE_EQ(out.body.angular_rad_s, steady.angular_rad_s);
      }
      if (static_cast<int>(i + 1) >= kTimeoutTicks) {
        for (double s : out.speed_m_s) EXPECT_EQ(s, 0.0);
        EXPECT_FALSE(out.enable);
        EXPECT_EQ(out.state, static_cast<int>(i + 1) == kTimeoutTicks ? CommandState::kGoingStale
                                                                      : CommandState::kStale);
      }
      // Never faster than the stop decelerations.
      EXPECT_LE(std::abs(out.body.linear_m_s - prev.linear_m_s),
                cfg.stop_linear_decel_m_s2 * kDt + 1e-12);
      EXPECT_LE(std::abs(out.body.angular_rad_s - prev.angular_rad_s),
                cfg.stop_angular_decel_rad_s2 * kDt + 1e-12);
      prev = out.body;
    }
    // The ramp is no earlier than needed: the tick before the age equals the timeout still
    // moves.
    EXPECT_TRUE(outs[kTimeoutTicks - 2].enable);
  }
}

TEST(PlanarController, LateButNotStaleCommandsDoNotSlowTheRobot) {
  // A 20 Hz gamepad (commands 50 ms apart, and gaps of up to 0.25 s) at its full deflection
  // (config/teleop.yaml: 40 mm/s, 0.5 rad/s): the stop ramp needs at most 0.25 s, so no
  // command gets old enough to start it.
  PlanarConfig cfg = Config();
  cfg.teleop_timeout_s = 0.5;
  for (const BodySpeed cmd : {BodySpeed{0.04, 0.0}, BodySpeed{0.0, 0.5}, BodySpeed{0.04, 0.3}}) {
    SCOPED_TRACE(testing::Message() << "v=" << cmd.linear_m_s << " omega=" << cmd.angular_rad_s);
    PlanarController pc(cfg);
    const BodySpeed steady = LimitWheelSpeed(cmd, kWf, kWb, cfg.max_wheel_speed_m_s);
    ASSERT_LE(StopRampSeconds(steady, cfg.stop_linear_decel_m_s2, cfg.stop_angular_decel_rad_s2),
              0.25);
    int64_t k = 0;
    const auto send = [&] {
      ASSERT_TRUE(pc.SetCommand(Cmd(cmd.linear_m_s, cmd.angular_rad_s), k * kTickUs));
    };
    for (; k < 1000; ++k) {  // 2 s at 20 Hz: at speed
      if (k % 25 == 0) send();
      pc.Step(k * kTickUs, kDt);
    }
    // Gaps of 50 ms, 0.1 s, 0.2 s, 0.25 s.
    for (const int gap : {25, 50, 100, 125, 25}) {
      send();
      for (int i = 0; i < gap; ++i, ++k) {
        const PlanarOutput out = pc.Step(k * kTickUs, kDt);
        EXPECT_EQ(out.state, CommandState::kActive) << "tick " << k;
        EXPECT_DOUBLE_EQ(out.body.linear_m_s, steady.linear_m_s) << "tick " << k;
        EXPECT_DOUBLE_EQ(out.body.angular_rad_s, steady.angular_rad_s) << "tick " << k;
      }
    }
  }
}

TEST(PlanarController, FreshCommandDuringTheEarlyRampResumesTracking) {
  PlanarConfig cfg = Config();
  cfg.teleop_timeout_s = 0.5;
  PlanarController pc(cfg);
  const std::vector<PlanarOutput> outs = DriveThenDie(pc, Cmd(0.02, 0.1), 500, 220);
  const PlanarOutput& ramping = outs.back();  // age 0.44 s
  ASSERT_EQ(ramping.state, CommandState::kGoingStale);
  ASSERT_LT(ramping.body.linear_m_s, 0.02);
  ASSERT_GT(ramping.body.linear_m_s, 0.0);
  int64_t k = 501 + 220;
  ASSERT_TRUE(pc.SetCommand(Cmd(0.02, 0.1), (k - 1) * kTickUs));  // arrived after the last tick
  PlanarOutput out = pc.Step(k++ * kTickUs, kDt);
  EXPECT_EQ(out.state, CommandState::kActive);
  EXPECT_TRUE(out.enable);
  // Back up at the usual acceleration limits, not a jump.
  EXPECT_NEAR(out.body.linear_m_s, ramping.body.linear_m_s + cfg.linear_accel_m_s2 * kDt, 1e-12);
  EXPECT_NEAR(out.body.angular_rad_s,
              std::min(0.1, ramping.body.angular_rad_s + cfg.angular_accel_rad_s2 * kDt), 1e-12);
  // Keeps up with a source publishing every tick.
  for (int i = 0; i < 200; ++i, ++k) {
    ASSERT_TRUE(pc.SetCommand(Cmd(0.02, 0.1), k * kTickUs));
    out = pc.Step(k * kTickUs, kDt);
    EXPECT_EQ(out.state, CommandState::kActive);
  }
  EXPECT_DOUBLE_EQ(out.body.linear_m_s, 0.02);
  EXPECT_DOUBLE_EQ(out.body.angular_rad_s, 0.1);
}

TEST(PlanarController, RejectedCommandDoesNotStopTheEarlyRamp) {
  PlanarController pc(Config());
  const std::vector<PlanarOutput> outs = DriveThenDie(pc, Cmd(0.02, 0.0), 500, 210);
  ASSERT_EQ(outs.back().state, CommandState::kGoingStale);
  EXPECT_FALSE(pc.SetCommand(Cmd(std::nan(""), 0.0), 710 * kTickUs));
  const PlanarOutput out = pc.Step(711 * kTickUs, kDt);
  EXPECT_EQ(out.state, CommandState::kGoingStale);
  EXPECT_LT(out.body.linear_m_s, outs.back().body.linear_m_s);
}

TEST(PlanarController, RampLongerThanTheTimeoutStartsAtTheFirstTickWithoutAFreshCommand) {
  PlanarConfig cfg = Config();
  cfg.teleop_timeout_s = 0.5;
  cfg.stop_linear_decel_m_s2 = 0.02;  // 1 s from 0.02 m/s: longer than the timeout
  PlanarController pc(cfg);
  // The source published every tick (age 0), so the command was tracked; the first tick
  // without a fresh command starts the ramp.
  const std::vector<PlanarOutput> outs = DriveThenDie(pc, Cmd(0.02, 0.0), 500, 600);
  EXPECT_EQ(outs[0].state, CommandState::kGoingStale);
  EXPECT_NEAR(outs[0].body.linear_m_s, 0.02 - 0.02 * kDt, 1e-12);
  // Clamped: zero 1 s after the last command instead of at the 0.5 s timeout.
  EXPECT_GT(outs[498].body.linear_m_s, 0.0);
  EXPECT_EQ(outs[499].body.linear_m_s, 0.0);
  EXPECT_EQ(outs[249].state, CommandState::kGoingStale);
  EXPECT_EQ(outs[250].state, CommandState::kStale);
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

TEST(PlanarController, ZeroTimeoutNeverStartsTheEarlyRamp) {
  PlanarConfig cfg = Config();
  cfg.teleop_timeout_s = 0.0;
  cfg.stop_linear_decel_m_s2 = 0.001;  // a 100 s ramp from 0.1 m/s
  PlanarController pc(cfg);
  const std::vector<PlanarOutput> outs = DriveThenDie(pc, Cmd(0.1, 0.5), 1500, 5000);
  for (const PlanarOutput& out : outs) {
    ASSERT_EQ(out.state, CommandState::kActive);
    ASSERT_EQ(out.body.linear_m_s, outs[0].body.linear_m_s);
  }
  EXPECT_GT(outs[0].body.linear_m_s, 0.0);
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

// One teleop source at a time: the first source heard has the robot; another is refused
// until the first has been silent for teleop_timeout_s; a stop from any source is taken.
TEST(PlanarController, OneTeleopSourceAtATimeAndAStopFromAnyIsTaken) {
  PlanarController pc(Config());
  const int64_t timeout_us = std::llround(Config().teleop_timeout_s * 1e6);
  auto from = [](const char* source, TeleopCommand c) {
    c.source = source;
    return c;
  };
  EXPECT_EQ(pc.Take(from("gamepad", Cmd(0.02, 0.0)), 0), Offer::kTaken);
  EXPECT_EQ(pc.source(), "gamepad");
  EXPECT_EQ(pc.Take(from("keyboard", Cmd(0.05, 0.0)), 2000), Offer::kOtherSource);
  EXPECT_EQ(pc.Take(from("gamepad", Cmd(0.03, 0.0)), 4000), Offer::kTaken);
  EXPECT_EQ(pc.Take(from("keyboard", Cmd(0.0, 0.0)), 6000), Offer::kTaken);          // stop
  EXPECT_EQ(pc.Take(from("keyboard", Cmd(0.05, 0.0, false)), 8000), Offer::kTaken);  // deadman
  EXPECT_EQ(pc.source(), "gamepad");  // a stop does not take the robot
  int64_t k = 5;
  EXPECT_EQ(RunTicks(pc, &k, 100).body.linear_m_s, 0.0);  // the stop took effect
  EXPECT_EQ(pc.Take(from("keyboard", Cmd(0.05, 0.0)), 4000 + timeout_us), Offer::kOtherSource);
  EXPECT_EQ(pc.Take(from("keyboard", Cmd(0.05, 0.0)), 4001 + timeout_us), Offer::kTaken);
  EXPECT_EQ(pc.source(), "keyboard");  // the gamepad has been silent for the timeout
  EXPECT_EQ(pc.Take(from("gamepad", Cmd(1e9, 0.0)), 4002 + timeout_us), Offer::kInvalid);
}

// The tick clock went back (a restarted simulator, or a forged far-future tick before): the
// command and the owner timed on the old clock are dropped, so neither outlives its timeout
// in the new epoch.
TEST(PlanarController, NewEpochDropsTheCommandAndTheSourceTimedOnTheOldClock) {
  PlanarController pc(Config());
  TeleopCommand gamepad = Cmd(0.02, 0.0);
  gamepad.source = "gamepad";
  int64_t k = 1800000;  // 3600 s of 2 ms ticks
  ASSERT_TRUE(pc.SetCommand(gamepad, k * kTickUs));
  EXPECT_GT(RunTicks(pc, &k, 100).body.linear_m_s, 0.0);
  pc.NewEpoch();
  k = 0;
  const PlanarOutput out = RunTicks(pc, &k, 100);
  EXPECT_EQ(out.state, CommandState::kNone);
  EXPECT_EQ(out.body.linear_m_s, 0.0);  // ramped to zero, not driven for another hour
  EXPECT_FALSE(out.enable);
  TeleopCommand keyboard = Cmd(0.03, 0.0);
  keyboard.source = "keyboard";
  EXPECT_EQ(pc.Take(keyboard, k * kTickUs), Offer::kTaken);  // the gamepad no longer owns it
  EXPECT_EQ(pc.source(), "keyboard");
}

}  // namespace
}  // namespace occ::planar
