#include "drivetrain/drivetrain_model.h"

#include <cmath>

#include "common/config.h"

namespace occ::drivetrain {
namespace {

const char* const kWheelNames[kNumWheels] = {"FL", "FR", "RR", "RL"};

MotorModel ReadMotor(const ConfigReader& c, const MotorModel& nominal, double gear_ratio) {
  MotorModel m = nominal;
  if (c.Has("sign")) {
    const int64_t sign = c.GetInt("sign", -1, 1);
    if (sign == 0) c.Fail("sign", "value 0 is not a sign (must be 1 or -1)");
    m.sign = static_cast<double>(sign);
  }
  const bool has_kt = c.Has("torque_constant_nm_a");
  const bool has_eff = c.Has("gear_efficiency");
  const bool has_gain = c.Has("torque_gain_nm_a");
  if (has_gain && (has_kt || has_eff)) {
    c.Fail("torque_gain_nm_a",
           "give either torque_gain_nm_a or torque_constant_nm_a and "
           "gear_efficiency, not both");
  }
  if (has_kt != has_eff) {
    c.Fail(has_kt ? "gear_efficiency" : "torque_constant_nm_a",
           "torque_constant_nm_a and gear_efficiency go together");
  }
  if (has_gain) m.torque_gain_nm_a = c.GetDouble("torque_gain_nm_a", Range::Closed(1e-3, 100.0));
  if (has_kt) {
    const double kt = c.GetDouble("torque_constant_nm_a", Range::Closed(1e-4, 1.0));
    const double eff = c.GetDouble("gear_efficiency", {0.0, 1.0, true, false});
    m.torque_gain_nm_a = kt * gear_ratio * eff;
  }
  c.Finish();
  return m;
}

DrivetrainModel ReadCalibration(const ConfigReader& c, const DrivetrainModel& nominal) {
  DrivetrainModel model = nominal;
  const std::vector<ConfigReader> motors = c.Children("motors");
  if (motors.size() != kNumWheels) {
    c.Fail("motors",
           "has " + std::to_string(motors.size()) + " entries, expected 4 (FL, FR, RR, RL)");
  }
  for (int i = 0; i < kNumWheels; ++i) {
    if (motors[i].Has("name") && motors[i].GetString("name") != kWheelNames[i]) {
      motors[i].Fail("name", "value '" + motors[i].GetString("name") + "' is not " +
                                 kWheelNames[i] + " (order FL, FR, RR, RL)");
    }
    model.motors[i] = ReadMotor(motors[i], nominal.motors[i], nominal.gear_ratio);
  }
  // The calibration tool's other sections: its inputs, the fit statistics (calib/README.md)
  // and the feedback node's gains.
  c.Ignore("source");
  c.Ignore("fit");
  c.Ignore("feedback");
  c.Finish();
  return model;
}

}  // namespace

const char* WheelName(int wheel) { return kWheelNames[wheel]; }

DrivetrainModel ModelFromRobot(const RobotConfig& robot) {
  DrivetrainModel model;
  model.gear_ratio = robot.gear_ratio;
  model.wheel_radius_m = robot.geometry.wheel_radius_m;
  for (int i = 0; i < kNumWheels; ++i) {
    model.motors[i].sign = robot.motor_sign[i];
    model.motors[i].torque_gain_nm_a =
        robot.motor.torque_constant_nm_a * robot.gear_ratio * robot.gear_efficiency;
  }
  return model;
}

DrivetrainModel LoadCalibration(const std::string& path, const DrivetrainModel& nominal) {
  return ReadCalibration(ConfigReader::FromFile(path), nominal);
}

DrivetrainModel ParseCalibration(const std::string& yaml, const std::string& origin,
                                 const DrivetrainModel& nominal) {
  return ReadCalibration(ConfigReader::FromString(yaml, origin), nominal);
}

WheelState MotorToWheel(const MotorState& m, const DrivetrainModel& model) {
  WheelState w;
  w.utime = m.utime;
  w.seq = m.seq;
  for (int i = 0; i < kNumWheels; ++i) {
    const MotorModel& motor = model.motors[i];
    const bool finite = std::isfinite(m.position_rad[i]) && std::isfinite(m.velocity_rad_s[i]) &&
                        std::isfinite(m.current_a[i]);
    w.valid[i] = finite && motor_status::Usable(m.status[i]);
    if (!w.valid[i]) continue;
    w.angle_rad[i] = MotorTravelToWheel(m.position_rad[i], i, model);
    w.speed_m_s[i] = MotorToRimSpeed(m.velocity_rad_s[i], i, model);
    w.torque_nm[i] = motor.sign * m.current_a[i] * motor.torque_gain_nm_a;
  }
  return w;
}

double RimSpeedToMotor(double speed_m_s, int wheel, const DrivetrainModel& model) {
  return model.motors[wheel].sign * speed_m_s / model.wheel_radius_m * model.gear_ratio;
}

double MotorToRimSpeed(double velocity_rad_s, int wheel, const DrivetrainModel& model) {
  return model.motors[wheel].sign * velocity_rad_s / model.gear_ratio * model.wheel_radius_m;
}

double MotorTravelToWheel(double travel_rad, int wheel, const DrivetrainModel& model) {
  return model.motors[wheel].sign * travel_rad / model.gear_ratio;
}

std::array<double, kNumWheels> MotorTravelToWheel(const std::array<double, kNumWheels>& travel_rad,
                                                  const DrivetrainModel& model) {
  std::array<double, kNumWheels> out{};
  for (int i = 0; i < kNumWheels; ++i) out[i] = MotorTravelToWheel(travel_rad[i], i, model);
  return out;
}

double WheelToMotor(double wheel_rad, int wheel, const DrivetrainModel& model) {
  return model.motors[wheel].sign * model.gear_ratio * wheel_rad;
}

double ForwardMotor(double motor_value, int wheel, const DrivetrainModel& model) {
  return model.motors[wheel].sign * motor_value;
}

double GearUp(double wheel_rad, const DrivetrainModel& model) {
  return model.gear_ratio * wheel_rad;
}

double NominalWheelTorque(const RobotConfig& robot, double current_a) {
  return current_a * robot.motor.torque_constant_nm_a * robot.gear_ratio * robot.gear_efficiency;
}

}  // namespace occ::drivetrain
