#include "common/robot_config.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "common/config.h"

namespace occ {
namespace {

std::string ShippedRobotYaml() {
  std::ifstream in("config/robot.yaml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(RobotConfig, ShippedFileHoldsTheThesisNumbers) {
  const RobotConfig r = LoadRobotConfig("config/robot.yaml");
  EXPECT_DOUBLE_EQ(r.geometry.wheel_radius_m, 0.030);
  EXPECT_DOUBLE_EQ(r.geometry.wheel_distance_m, 0.050);
  EXPECT_DOUBLE_EQ(r.geometry.w_front_m, 0.160);
  EXPECT_DOUBLE_EQ(r.geometry.w_rear_m, 0.110);
  EXPECT_DOUBLE_EQ(r.gear_ratio, 198.0 * 16.0 / 12.0);
  EXPECT_DOUBLE_EQ(r.magnet_force_n, 400.0);
  EXPECT_EQ(r.motor_sign, (std::array<double, 4>{1, -1, -1, 1}));
  // The current limit is the thesis' 4 N m wheel torque rating.
  const double wheel_torque_at_limit = r.controller.current_limit_a * r.motor.torque_constant_nm_a *
                                       r.gear_ratio * r.gear_efficiency;
  EXPECT_NEAR(wheel_torque_at_limit, r.wheel_torque_rating_nm, 0.05);
}

TEST(RobotConfig, UnknownKeyIsRejectedNamingFileKeyAndValue) {
  const std::string yaml = ShippedRobotYaml() + "wheel_radious_m: 0.03\n";
  try {
    ParseRobotConfig(yaml, "bad_robot.yaml");
    FAIL() << "accepted an unknown key";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "bad_robot.yaml: wheel_radious_m: unknown key (value '0.03')");
  }
}

TEST(RobotConfig, NegativeWheelRadiusIsRejectedNamingFileKeyAndValue) {
  const std::string yaml =
      Replace(ShippedRobotYaml(), "wheel_radius_m: 0.030", "wheel_radius_m: -0.030");
  try {
    ParseRobotConfig(yaml, "bad_robot.yaml");
    FAIL() << "accepted a negative radius";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(
        e.what(),
        "bad_robot.yaml: geometry.wheel_radius_m: value -0.03 is out of range (must be > 0)");
  }
}

TEST(RobotConfig, MotorSignMustBePlusOrMinusOne) {
  const std::string yaml =
      Replace(ShippedRobotYaml(), "motor_sign: [1, -1, -1, 1]", "motor_sign: [1, -1, 0.5, 1]");
  EXPECT_THROW(ParseRobotConfig(yaml, "r.yaml"), ConfigError);
}

}  // namespace
}  // namespace occ
