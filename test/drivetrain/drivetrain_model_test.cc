// Drivetrain model: sign handling, gear and units, validity, calibration file.
#include "drivetrain/drivetrain_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/config.h"

namespace occ::drivetrain {
namespace {

constexpr uint32_t kEnabled = 1u << 0;
constexpr uint32_t kFault = 1u << 1;

DrivetrainModel Nominal() { return ModelFromRobot(RobotConfig{}); }

MotorState Enabled() {
  MotorState m;
  m.status.fill(static_cast<int32_t>(kEnabled));
  return m;
}

TEST(DrivetrainModel, NominalTorqueGainIsKtTimesGearTimesEfficiency) {
  const RobotConfig robot;
  const DrivetrainModel model = ModelFromRobot(robot);
  for (const MotorModel& m : model.motors) {
    EXPECT_DOUBLE_EQ(m.torque_gain_nm_a, 0.0134 * 264.0 * 0.65);
  }
  EXPECT_EQ(model.motors[kFrontLeft].sign, 1.0);
  EXPECT_EQ(model.motors[kFrontRight].sign, -1.0);
  EXPECT_EQ(model.motors[kRearRight].sign, -1.0);
  EXPECT_EQ(model.motors[kRearLeft].sign, 1.0);
}

TEST(DrivetrainModel, MirroredMotorCommandedForwardTurnsTheWheelForward) {
  const DrivetrainModel model = Nominal();
  const double forward = 0.02;  // m/s rim speed, every wheel
  for (int i = 0; i < kNumWheels; ++i) {
    const double motor = RimSpeedToMotor(forward, i, model);
    // A right motor (mirrored) must turn negative in its own convention ...
    EXPECT_EQ(std::signbit(motor), !IsLeft(i)) << "wheel " << i;
    // ... and reading that motor speed back gives a forward wheel.
    MotorState m = Enabled();
    m.velocity_rad_s[i] = motor;
    const WheelState w = MotorToWheel(m, model);
    EXPECT_NEAR(w.speed_m_s[i], forward, 1e-15) << "wheel " << i;
  }
}

TEST(DrivetrainModel, RimSpeedToMotorScalesByGearOverRadius) {
  const DrivetrainModel model = Nominal();
  // 20 mm/s at r = 30 mm is 0.667 rad/s at the wheel, x264 at the motor.
  EXPECT_NEAR(RimSpeedToMotor(0.02, kFrontLeft, model), 0.02 / 0.03 * 264.0, 1e-12);
}

TEST(DrivetrainModel, MotorStateConvertsToWheelAngleSpeedAndTorque) {
  const DrivetrainModel model = Nominal();
  MotorState m = Enabled();
  m.utime = 123456;
  m.seq = 42;
  m.position_rad = {264.0, -264.0, -528.0, 528.0};  // one and two wheel radians
  m.velocity_rad_s = {88.0, -88.0, -88.0, 88.0};
  m.current_a = {0.5, -0.5, -1.0, 1.0};
  const WheelState w = MotorToWheel(m, model);
  EXPECT_EQ(w.utime, 123456);
  EXPECT_EQ(w.seq, 42);
  const double gain = 0.0134 * 264.0 * 0.65;
  const double angle[] = {1.0, 1.0, 2.0, 2.0};
  const double torque[] = {0.5 * gain, 0.5 * gain, gain, gain};
  for (int i = 0; i < kNumWheels; ++i) {
    EXPECT_TRUE(w.valid[i]);
    EXPECT_NEAR(w.angle_rad[i], angle[i], 1e-12);
    EXPECT_NEAR(w.speed_m_s[i], 88.0 / 264.0 * 0.03, 1e-12);
    EXPECT_NEAR(w.torque_nm[i], torque[i], 1e-12);
  }
}

TEST(DrivetrainModel, FaultedOrDisabledOrNonFiniteMotorIsInvalidWithZeros) {
  const DrivetrainModel model = Nominal();
  MotorState m = Enabled();
  m.velocity_rad_s = {10.0, 10.0, 10.0, 10.0};
  m.status[kFrontLeft] = static_cast<int32_t>(kEnabled | kFault);
  m.status[kFrontRight] = 0;  // not Operation Enabled
  m.current_a[kRearRight] = std::numeric_limits<double>::quiet_NaN();
  const WheelState w = MotorToWheel(m, model);
  EXPECT_FALSE(w.valid[kFrontLeft]);
  EXPECT_FALSE(w.valid[kFrontRight]);
  EXPECT_FALSE(w.valid[kRearRight]);
  EXPECT_TRUE(w.valid[kRearLeft]);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(w.speed_m_s[i], 0.0);
    EXPECT_EQ(w.torque_nm[i], 0.0);
  }
}

TEST(DrivetrainModel, ValidExactlyWhereMotorStatusUsable) {
  const DrivetrainModel model = Nominal();
  for (int32_t s = 0; s < (1 << 10); ++s) {
    MotorState m = Enabled();
    m.status[0] = s;
    EXPECT_EQ(MotorToWheel(m, model).valid[0], motor_status::Usable(s)) << s;
  }
}

TEST(DrivetrainModel, WarningBitsLeaveTheDataValid) {
  MotorState m = Enabled();
  m.status[0] = static_cast<int32_t>(kEnabled | (1u << 4) | (1u << 3));  // warning, EMCY
  EXPECT_TRUE(MotorToWheel(m, Nominal()).valid[0]);
}

TEST(Calibration, PerMotorConstantsAndSignsApply) {
  const std::string yaml =
      "motors:\n"
      "  - {name: FL, torque_gain_nm_a: 2.0}\n"
      "  - {name: FR, torque_constant_nm_a: 0.01, gear_efficiency: 0.5}\n"
      "  - {sign: 1}\n"
      "  - {}\n";
  const DrivetrainModel model = ParseCalibration(yaml, "cal.yaml", Nominal());
  EXPECT_DOUBLE_EQ(model.motors[0].torque_gain_nm_a, 2.0);
  EXPECT_DOUBLE_EQ(model.motors[1].torque_gain_nm_a, 0.01 * 264.0 * 0.5);
  EXPECT_EQ(model.motors[1].sign, -1.0);  // nominal kept
  EXPECT_EQ(model.motors[2].sign, 1.0);   // overridden
  EXPECT_DOUBLE_EQ(model.motors[3].torque_gain_nm_a, Nominal().motors[3].torque_gain_nm_a);
}

void ExpectRejected(const std::string& yaml, const std::string& key) {
  try {
    ParseCalibration(yaml, "cal.yaml", Nominal());
    ADD_FAILURE() << "accepted: " << yaml;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cal.yaml: " + key), std::string::npos) << e.what();
  }
}

TEST(Calibration, BadFilesAreRejectedNamingTheKey) {
  ExpectRejected("motors:\n  - {}\n  - {}\n  - {}\n", "motors");
  ExpectRejected("motors:\n  - {sign: 0}\n  - {}\n  - {}\n  - {}\n", "motors[0].sign");
  ExpectRejected("motors:\n  - {}\n  - {torque_gain_nm_a: -1}\n  - {}\n  - {}\n",
                 "motors[1].torque_gain_nm_a");
  ExpectRejected("motors:\n  - {}\n  - {}\n  - {torque_constant_nm_a: 0.01}\n  - {}\n",
                 "motors[2].gear_efficiency");
  ExpectRejected(
      "motors:\n  - {}\n  - {}\n  - {}\n  - {torque_gain_nm_a: 2, gear_efficiency: 0.6, "
      "torque_constant_nm_a: 0.01}\n",
      "motors[3].torque_gain_nm_a");
  ExpectRejected("motors:\n  - {name: FR}\n  - {}\n  - {}\n  - {}\n", "motors[0].name");
  ExpectRejected("motors:\n  - {kt: 1}\n  - {}\n  - {}\n  - {}\n", "motors[0].kt");
}

}  // namespace
}  // namespace occ::drivetrain
