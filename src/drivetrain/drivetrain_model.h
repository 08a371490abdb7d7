// Drivetrain model: the only place that knows the gear ratio, the motor signs and the
// motor-side units (docs/DESIGN.md §3). Motor side uses the motor sign convention (left and
// right motors are mounted mirrored); wheel side is positive = forward for every wheel.
//
//   wheel angle  [rad] = sign * motor position / gear
//   rim speed    [m/s] = sign * motor velocity / gear * r
//   wheel torque [N m] = sign * motor current * torque_gain,
//                        torque_gain = k_t * gear * efficiency (docs/DESIGN.md §8)
//   motor target [rad/s] = sign * rim speed / r * gear
//   motor side, forward sign = sign * motor side = gear * wheel side
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "common/motor_status.h"
#include "common/robot_config.h"
#include "common/stage_types.h"

namespace occ::drivetrain {

struct MotorModel {
  double sign = 1.0;              // +1 or -1: motor positive turns the wheel forward if +1
  double torque_gain_nm_a = 2.3;  // wheel torque per motor amp [N m/A]
};

struct DrivetrainModel {
  double gear_ratio = 264.0;  // motor : wheel
  double wheel_radius_m = 0.030;
  std::array<MotorModel, kNumWheels> motors;
};

// Nominal model from config/robot.yaml: k_t * gear * efficiency for every motor.
DrivetrainModel ModelFromRobot(const RobotConfig& robot);

// Per-motor calibration file (written by the calibration tool, format in README.md):
//   motors:            # exactly four entries, order FL, FR, RR, RL
//     - sign: 1                        # optional, default from robot.yaml
//       torque_constant_nm_a: 0.0131   # k_t, together with ...
//       gear_efficiency: 0.66          # ... efficiency, or instead of both:
//       torque_gain_nm_a: 2.28         # combined k_t * gear * efficiency
// Returns `nominal` with the file's values applied; throws ConfigError naming the key.
DrivetrainModel LoadCalibration(const std::string& path, const DrivetrainModel& nominal);
DrivetrainModel ParseCalibration(const std::string& yaml, const std::string& origin,
                                 const DrivetrainModel& nominal);

// Motor-side tick as reported by the controllers.
struct MotorState {
  int64_t utime = 0;
  int64_t seq = 0;
  std::array<double, kNumWheels> position_rad{};
  std::array<double, kNumWheels> velocity_rad_s{};
  std::array<double, kNumWheels> current_a{};
  std::array<int32_t, kNumWheels> status{};
};

// "FL", "FR", "RR", "RL".
const char* WheelName(int wheel);

// Converts one tick. A wheel whose status is not motor_status::Usable (the one rule:
// src/common/motor_status.h), or whose data is non-finite, gets valid = false and zeros
// (never NaN downstream).
WheelState MotorToWheel(const MotorState& m, const DrivetrainModel& model);

// Motor shaft target for a wheel rim speed.
double RimSpeedToMotor(double speed_m_s, int wheel, const DrivetrainModel& model);

// Rim speed for a motor velocity (motor sign): sign * velocity / gear * r.
double MotorToRimSpeed(double velocity_rad_s, int wheel, const DrivetrainModel& model);

// Wheel angle travelled for a motor travel (motor sign): sign * travel / gear.
double MotorTravelToWheel(double travel_rad, int wheel, const DrivetrainModel& model);
std::array<double, kNumWheels> MotorTravelToWheel(const std::array<double, kNumWheels>& travel_rad,
                                                  const DrivetrainModel& model);

// Motor angle or rate (motor sign) for a wheel angle or rate: sign * gear * wheel.
double WheelToMotor(double wheel_rad, int wheel, const DrivetrainModel& model);

// Motor side in the forward sign from the motor sign and back: sign * value.
double ForwardMotor(double motor_value, int wheel, const DrivetrainModel& model);

// Motor angle or rate in the forward sign for a wheel angle or rate: gear * wheel.
double GearUp(double wheel_rad, const DrivetrainModel& model);

// Wheel torque [N m] of a current with the nominal constants of config/robot.yaml,
// current * k_t * gear * efficiency in that order (the simulator's reading of its currents
// and the torque of a current limit or noise level).
double NominalWheelTorque(const RobotConfig& robot, double current_a);

}  // namespace occ::drivetrain
