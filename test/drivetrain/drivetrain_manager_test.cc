// Drivetrain manager: speed/acceleration/jerk limits, stale set-point hold, ordering, forged
// far-future times, drive hold.
#include "drivetrain/drivetrain_manager.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "common/config.h"
#include "common/motor_status.h"
#include "common/tick_clock.h"

namespace occ::drivetrain {
namespace {

constexpr int64_t kTickUs = 2000;
constexpr double kDt = 2e-3;

TEST(SetpointShaper, StepIsLimitedInAccelerationAndJerkAndLandsWithoutOvershoot) {
  const ShaperLimits lim{0.1, 0.5, 50.0};
  SetpointShaper s(lim);
  std::vector<double> v{0.0};
  for (int i = 0; i < 200; ++i) v.push_back(s.Step(0.02, kDt));
  double prev_a = 0.0;
  for (size_t i = 1; i < v.size(); ++i) {
    const double a = (v[i] - v[i - 1]) / kDt;
    EXPECT_LE(std::abs(a), lim.max_accel_m_s2 + 1e-9) << i;
    EXPECT_LE(std::abs(a - prev_a), lim.max_jerk_m_s3 * kDt + 1e-9) << i;
    EXPECT_LE(v[i], 0.02 + 1e-15) << i;
    prev_a = a;
  }
  EXPECT_DOUBLE_EQ(v.back(), 0.02);
  // Jerk-limited: the first step moves by at most j*dt^2.
  EXPECT_NEAR(v[1], lim.max_jerk_m_s3 * kDt * kDt, 1e-15);
}

TEST(SetpointShaper, LargeStepReachesTheAccelerationLimit) {
  const ShaperLimits lim{0.1, 0.5, 50.0};
  SetpointShaper s(lim);
  double prev = 0.0;
  double max_a = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double v = s.Step(0.1, kDt);
    max_a = std::max(max_a, (v - prev) / kDt);
    prev = v;
  }
  EXPECT_NEAR(max_a, lim.max_accel_m_s2, 1e-9);
  EXPECT_DOUBLE_EQ(prev, 0.1);
}

TEST(SetpointShaper, SpeedIsClampedToTheLimit) {
  SetpointShaper s({0.05, 100.0, 1e5});
  double v = 0.0;
  for (int i = 0; i < 100; ++i) v = s.Step(-1.0, kDt);
  EXPECT_DOUBLE_EQ(v, -0.05);
}

DrivetrainConfig Config() {
  DrivetrainConfig c;
  c.limits = {0.1, 0.5, 50.0};
  c.setpoint_timeout_s = 0.020;
  return c;
}

MotorState Tick(int64_t k) {
  MotorState m;
  m.seq = k;
  m.utime = 5000000 + k * kTickUs;
  m.status.fill(1);
  return m;
}

WheelSetpoints Setpoint(int64_t k, double speed, bool enable = true) {
  WheelSetpoints s;
  s.seq = k;
  s.utime = 5000000 + k * kTickUs;
  s.speed_m_s.fill(speed);
  s.enable = enable;
  return s;
}

TEST(DrivetrainManager, ForwardSetpointBecomesMirroredMotorCommandsWithTheSetpointsSeq) {
  DrivetrainManager dm(Config(), ModelFromRobot(RobotConfig{}));
  SetpointResult r;
  for (int64_t k = 0; k < 100; ++k) {
    dm.OnMotorState(Tick(k));
    r = dm.OnSetpoint(Setpoint(k, 0.02));
    ASSERT_TRUE(r.command);
    EXPECT_EQ(r.command->seq, k);
    EXPECT_EQ(r.command->utime, Tick(k).utime);
  }
  const double motor = 0.02 / 0.03 * 264.0;
  EXPECT_NEAR(r.command->velocity_rad_s[kFrontLeft], motor, 1e-9);
  EXPECT_NEAR(r.command->velocity_rad_s[kFrontRight], -motor, 1e-9);
  EXPECT_NEAR(r.command->velocity_rad_s[kRearRight], -motor, 1e-9);
  EXPECT_NEAR(r.command->velocity_rad_s[kRearLeft], motor, 1e-9);
  EXPECT_TRUE(r.command->enable);
}

TEST(DrivetrainManager, HoldsBeforeTheFirstSetpointAfterTheTimeout) {
  DrivetrainManager dm(Config(), ModelFromRobot(RobotConfig{}));
  EXPECT_FALSE(dm.OnMotorState(Tick(0)).hold_command);
  EXPECT_FALSE(dm.OnMotorState(Tick(10)).hold_command);  // exactly 20 ms
  const TickResult r = dm.OnMotorState(Tick(11));
  ASSERT_TRUE(r.hold_command);
  EXPECT_EQ(r.hold_command->seq, 11);
  EXPECT_FALSE(r.hold_command->enable);
}

TEST(DrivetrainManager, StaleSetpointHoldsZeroWithinTimeoutPlusOneTickAndReleases) {
  DrivetrainManager dm(Config(), ModelFromRobot(RobotConfig{}));
  int64_t k = 0;
  for (; k < 100; ++k) {
    ASSERT_FALSE(dm.OnMotorState(Tick(k)).hold_command) << k;
    dm.OnSetpoint(Setpoint(k, 0.02));
  }
  // Set-points stop after tick 99: ticks up to 99 + 10 (20 ms) are fine, the next holds.
  for (; k <= 109; ++k) EXPECT_FALSE(dm.OnMotorState(Tick(k)).hold_command) << k;
  TickResult r = dm.OnMotorState(Tick(k++));
  ASSERT_TRUE(r.hold_command);
  EXPECT_EQ(r.event, HoldEvent::kEntered);
  for (double v : r.hold_command->velocity_rad_s) EXPECT_EQ(v, 0.0);
  r = dm.OnMotorState(Tick(k++));
  ASSERT_TRUE(r.hold_command);
  EXPECT_EQ(r.event, HoldEvent::kNone);  // one log line per transition
  EXPECT_TRUE(dm.holding());
  // A fresh set-point releases the hold and ramps up from zero (jerk limit).
  const SetpointResult s = dm.OnSetpoint(Setpoint(k - 1, 0.02));
  ASSERT_TRUE(s.command);
  EXPECT_EQ(s.event, HoldEvent::kLeft);
  EXPECT_LT(std::abs(s.command->velocity_rad_s[0]), 0.02 / 0.03 * 264.0 * 0.01);
  EXPECT_FALSE(dm.holding());
}

TEST(DrivetrainManager, SetpointOlderThanTimeoutAtNewestTickIsIgnoredAsStale) {
  DrivetrainManager dm(Config(), ModelFromRobot(RobotConfig{}));
  dm.OnMotorState(Tick(20));
  const SetpointResult r = dm.OnSetpoint(Setpoint(5, 0.02));  // 30 ms old
  EXPECT_FALSE(r.command);
  EXPECT_TRUE(r.stale);
}

TEST(DrivetrainManager, NonFiniteOrRepeatedSetpointIsRejected) {
  DrivetrainManager dm(Config(), ModelFromRobot(RobotConfig{}));
  dm.OnMotorState(Tick(0));
  WheelSetpoints bad = Setpoint(0, 0.02);
  bad.speed_m_s[2] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(dm.OnSetpoint(bad).command);
  EXPECT_TRUE(dm.OnSetpoint(Setpoint(1, 0.02)).command);
  EXPECT_FALSE(dm.OnSetpoint(Setpoint(1, 0.02)).command);
  EXPECT_FALSE(dm.OnSetpoint(Setpoint(0, 0.02)).command);
}

TEST(DrivetrainManager, DisabledSetpointRampsToZeroThenDisablesTheDrives) {
  DrivetrainManager dm(Config(), ModelFromRobot(RobotConfig{}));
  int64_t k = 0;
  for (; k < 100; ++k) {
    dm.OnMotorState(Tick(k));
    dm.OnSetpoint(Setpoint(k, 0.02));
  }
  SetpointResult r;
  dm.OnMotorState(Tick(k));
  r = dm.OnSetpoint(Setpoint(k++, 0.02, false));
  EXPECT_TRUE(r.command->enable);
  EXPECT_GT(r.command->velocity_rad_s[0], 0.0);
  for (; k < 200; ++k) {
    dm.OnMotorState(Tick(k));
    r = dm.OnSetpoint(Setpoint(k, 0.02, false));
  }
  EXPECT_EQ(r.command->velocity_rad_s[0], 0.0);
  EXPECT_FALSE(r.command->enable);
}

constexpr int64_t kHourUs = 3600000000;

// Drives at `speed` from tick `from` to tick `to` (exclusive), one set-point per tick.
// Returns how many set-points gave a command that follows them (enabled, not a hold).
int DriveTicks(DrivetrainManager& dm, int64_t from, int64_t to, double speed) {
  int followed = 0;
  for (int64_t k = from; k < to; ++k) {
    const TickResult t = dm.OnMotorState(Tick(k));
    const SetpointResult r = dm.OnSetpoint(Setpoint(k, speed));
    if (!t.hold_command && r.command && r.command->enable) ++followed;
  }
  return followed;
}

double Motor(double rim_speed_m_s) { return rim_speed_m_s / 0.03 * 264.0; }

TEST(DrivetrainManager, FarFutureTickCostsOnlyThatTickAndTheRealTicksStartANewEpoch) {
  DrivetrainManager dm(Config(), ModelFromRobot(RobotConfig{}));
  ASSERT_EQ(DriveTicks(dm, 0, 100, 0.02), 100);
  MotorState forged = Tick(100);
  forged.utime += kHourUs;
  const TickResult f = dm.OnMotorState(forged);
  ASSERT_TRUE(f.hold_command);  // the forged tick itself: the set-points look an hour old
  EXPECT_FALSE(f.new_epoch);
  // The real ticks are an hour behind it: a new epoch, not "stale" for an hour.
  const TickResult t = dm.OnMotorState(Tick(100));
  EXPECT_TRUE(t.new_epoch);
  EXPECT_FALSE(t.hold_command);
  SetpointResult r = dm.OnSetpoint(Setpoint(100, 0.02));
  ASSERT_TRUE(r.command);
  EXPECT_TRUE(r.command->enable);
  EXPECT_EQ(r.event, HoldEvent::kLeft);
  EXPECT_LT(std::abs(r.command->velocity_rad_s[kFrontLeft]), Motor(0.02) * 0.01);  // from rest
  EXPECT_EQ(DriveTicks(dm, 101, 200, 0.02), 99);
  r = dm.OnSetpoint(Setpoint(200, 0.02));
  EXPECT_NEAR(r.command->velocity_rad_s[kFrontLeft], Motor(0.02), 1e-9);
}

TEST(DrivetrainManager, SlightlyOlderTickIsNoNewEpoch) {
  DrivetrainManager dm(Config(), ModelFromRobot(RobotConfig{}));
  ASSERT_EQ(DriveTicks(dm, 0, 100, 0.02), 100);
  MotorState older = Tick(99);
  older.utime -= kMaxFutureUs;  // at the bound: the newest tick stays the newest
  const TickResult t = dm.OnMotorState(older);
  EXPECT_FALSE(t.new_epoch);
  EXPECT_FALSE(t.hold_command);
  EXPECT_EQ(DriveTicks(dm, 100, 110, 0.02), 10);
}

TEST(DrivetrainManager, RestartedTickSourceStartsANewEpochFromRest) {
  DrivetrainManager dm(Config(), ModelFromRobot(RobotConfig{}));
  ASSERT_EQ(DriveTicks(dm, 0, 100, 0.02), 100);
  // A respawned simulator: utime (and seq) from 0 again, 5 s behind.
  MotorState restart = Tick(0);
  restart.utime = 0;
  const TickResult t = dm.OnMotorState(restart);
  EXPECT_TRUE(t.new_epoch);
  EXPECT_EQ(t.event, HoldEvent::kEntered);
  EXPECT_TRUE(dm.holding());
  WheelSetpoints sp = Setpoint(0, 0.02);
  sp.utime = 0;
  const SetpointResult r = dm.OnSetpoint(sp);
  ASSERT_TRUE(r.command);
  EXPECT_LT(std::abs(r.command->velocity_rad_s[kFrontLeft]), Motor(0.02) * 0.01);
}

TEST(DrivetrainManager, FarFutureSetpointIsRejectedAndTheRealStreamGoesOn) {
  DrivetrainManager dm(Config(), ModelFromRobot(RobotConfig{}));
  ASSERT_EQ(DriveTicks(dm, 0, 100, 0.02), 100);
  WheelSetpoints forged = Setpoint(100, -0.05);
  forged.utime += kHourUs;
  const SetpointResult f = dm.OnSetpoint(forged);
  EXPECT_FALSE(f.command);
  EXPECT_TRUE(f.future);
  EXPECT_FALSE(f.stale);
  // Not taken: the real set-points are still newer, and follow on without a hold.
  EXPECT_EQ(DriveTicks(dm, 100, 200, 0.02), 100);
  const SetpointResult r = dm.OnSetpoint(Setpoint(200, 0.02));
  EXPECT_NEAR(r.command->velocity_rad_s[kFrontLeft], Motor(0.02), 1e-9);
  // At the bound it is taken: a set-point may be a little ahead of the newest tick.
  WheelSetpoints ahead = Setpoint(199, 0.02);  // tick 199 is the newest
  ahead.utime += kMaxFutureUs;
  EXPECT_TRUE(dm.OnSetpoint(ahead).command);
}

TEST(DrivetrainManager, FarFutureSetpointBeforeTheFirstTickIsForgottenAtIt) {
  DrivetrainManager dm(Config(), ModelFromRobot(RobotConfig{}));
  WheelSetpoints forged = Setpoint(0, -0.05);
  forged.utime += kHourUs;
  dm.OnSetpoint(forged);  // no tick to judge it against yet
  EXPECT_EQ(DriveTicks(dm, 0, 100, 0.02), 100);
}

MotorState TickWithStatus(int64_t k, int drive, int32_t status) {
  MotorState m = Tick(k);
  m.status[drive] = status;
  return m;
}

TEST(DrivetrainManager, FaultedDriveHoldsAllFourAtZeroUntilAllAreUsableThenResumesFromRest) {
  DrivetrainManager dm(Config(), ModelFromRobot(RobotConfig{}));
  ASSERT_EQ(DriveTicks(dm, 0, 100, 0.02), 100);
  int64_t k = 100;
  const int32_t faulted = motor_status::kOperationEnabled | motor_status::kFault;
  TickResult t = dm.OnMotorState(TickWithStatus(k, kRearRight, faulted));
  ASSERT_TRUE(t.hold_command);
  EXPECT_FALSE(t.hold_command->enable);
  EXPECT_EQ(t.hold_command->seq, k);
  for (double v : t.hold_command->velocity_rad_s) EXPECT_EQ(v, 0.0);
  EXPECT_EQ(t.drive_event, HoldEvent::kEntered);
  EXPECT_EQ(t.unusable_drives, 1u << kRearRight);
  EXPECT_FALSE(t.setpoint_stale);
  SetpointResult r = dm.OnSetpoint(Setpoint(k, 0.02));
  EXPECT_FALSE(r.command);
  EXPECT_TRUE(r.drives_held);
  EXPECT_TRUE(dm.holding());
  // Held for as long as the drive is faulted; the set-points stay fresh meanwhile.
  for (++k; k < 150; ++k) {
    t = dm.OnMotorState(TickWithStatus(k, kRearRight, faulted));
    ASSERT_TRUE(t.hold_command) << k;
    EXPECT_EQ(t.drive_event, HoldEvent::kNone);
    EXPECT_FALSE(t.setpoint_stale) << k;
    EXPECT_FALSE(dm.OnSetpoint(Setpoint(k, 0.02)).command) << k;
  }
  t = dm.OnMotorState(Tick(k));
  EXPECT_FALSE(t.hold_command);
  EXPECT_EQ(t.drive_event, HoldEvent::kLeft);
  EXPECT_FALSE(dm.holding());
  r = dm.OnSetpoint(Setpoint(k, 0.02));
  ASSERT_TRUE(r.command);
  EXPECT_TRUE(r.command->enable);
  EXPECT_LT(std::abs(r.command->velocity_rad_s[kFrontLeft]), Motor(0.02) * 0.01);  // from rest
  dm.OnMotorState(Tick(++k));
  r = dm.OnSetpoint(Setpoint(k, 0.02));
  EXPECT_GT(r.command->velocity_rad_s[kFrontLeft], 0.0);
  EXPECT_LT(r.command->velocity_rad_s[kFrontLeft], Motor(0.02) * 0.05);  // ramping up
}

TEST(DrivetrainManager, EveryReasonADriveIsNotUsableHoldsAllFour) {
  using namespace motor_status;
  for (const int32_t status : {kOperationEnabled | kFault, kOperationEnabled | kHeartbeatLost,
                               kOperationEnabled | kNoData, kQuickStop, kNotReady | kNoData, 0}) {
    DrivetrainManager dm(Config(), ModelFromRobot(RobotConfig{}));
    ASSERT_EQ(DriveTicks(dm, 0, 10, 0.02), 10);
    const TickResult t = dm.OnMotorState(TickWithStatus(10, kFrontRight, status));
    ASSERT_TRUE(t.hold_command) << status;
    EXPECT_EQ(t.unusable_drives, 1u << kFrontRight) << status;
    EXPECT_FALSE(dm.OnSetpoint(Setpoint(10, 0.02)).command) << status;
  }
}

TEST(DrivetrainManager, DrivesNotYetEnabledAtStartUpHold) {
  DrivetrainManager dm(Config(), ModelFromRobot(RobotConfig{}));
  MotorState booting = Tick(0);
  booting.status.fill(motor_status::kNotReady | motor_status::kNoData);  // the bridge booting
  const TickResult t = dm.OnMotorState(booting);
  ASSERT_TRUE(t.hold_command);
  EXPECT_EQ(t.unusable_drives, 0xfu);
  EXPECT_FALSE(dm.OnSetpoint(Setpoint(0, 0.02)).command);
}

// The simulator reports Operation Enabled only while commanded enabled, and nothing at all
// before the first command and after one with enable = false: all four disabled together,
// none failed. Holding there would keep its drives disabled for ever.
TEST(DrivetrainManager, AllFourDrivesReportingNoStatusBitAreDisabledNotFailed) {
  DrivetrainManager dm(Config(), ModelFromRobot(RobotConfig{}));
  MotorState disabled = Tick(0);
  disabled.status.fill(0);
  const TickResult t = dm.OnMotorState(disabled);
  EXPECT_FALSE(t.hold_command);
  EXPECT_EQ(t.unusable_drives, 0u);
  const SetpointResult r = dm.OnSetpoint(Setpoint(0, 0.02));
  ASSERT_TRUE(r.command);
  EXPECT_TRUE(r.command->enable);
}

TEST(DrivetrainConfig, ShippedConfigLoads) {
  const DrivetrainConfig c = LoadDrivetrainConfig("config/drivetrain.yaml");
  EXPECT_DOUBLE_EQ(c.setpoint_timeout_s, 0.020);
}

// The usable-motor rule is motor_status::Usable, not configuration: the former status
// mask keys are refused like any unknown key.
TEST(DrivetrainConfig, FormerStatusMaskKeysAreRejectedNamingTheKey) {
  for (const char* key : {"status_required_bits", "status_fault_bits"}) {
    try {
      ParseDrivetrainConfig(std::string("max_speed_m_s: 0.1\nmax_accel_m_s2: 0.5\n"
                                        "max_jerk_m_s3: 50\nsetpoint_timeout_s: 0.02\n") +
                                key + ": 0x106\n",
                            "dt.yaml");
      FAIL() << key;
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(std::string("dt.yaml: ") + key), std::string::npos) << what;
      EXPECT_NE(what.find("unknown key"), std::string::npos) << what;
    }
  }
}

TEST(DrivetrainConfig, ZeroJerkLimitIsRejectedNamingTheKey) {
  try {
    ParseDrivetrainConfig(
        "max_speed_m_s: 0.1\nmax_accel_m_s2: 0.5\nmax_jerk_m_s3: 0\nsetpoint_timeout_s: 0.02\n",
        "dt.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("dt.yaml: max_jerk_m_s3"), std::string::npos);
  }
}

}  // namespace
}  // namespace occ::drivetrain
