#include "common/robot_config.h"

#include "common/config.h"

namespace occ {
namespace {

Geometry ReadGeometry(const ConfigReader& c) {
  Geometry g;
  g.wheel_radius_m = c.GetDouble("wheel_radius_m", Range::Positive());
  g.wheel_distance_m = c.GetDouble("wheel_distance_m", Range::Positive());
  g.length_m = c.GetDouble("length_m", Range::Positive());
  g.w_front_m = c.GetDouble("w_front_m", Range::Positive());
  g.w_rear_m = c.GetDouble("w_rear_m", Range::Positive());
  g.l_front_m = c.GetDouble("l_front_m", Range::NonNegative());
  g.l_rear_m = c.GetDouble("l_rear_m", Range::NonNegative());
  c.Finish();
  if (g.wheel_distance_m >= 2.0 * g.length_m) {
    c.Fail("wheel_distance_m", "must be shorter than the robot");
  }
  return g;
}

MotorParams ReadMotor(const ConfigReader& c) {
  MotorParams m;
  m.resistance_ohm = c.GetDouble("resistance_ohm", Range::Positive());
  m.inductance_h = c.GetDouble("inductance_h", Range::Positive());
  m.torque_constant_nm_a = c.GetDouble("torque_constant_nm_a", Range::Positive());
  m.back_emf_v_s_rad = c.GetDouble("back_emf_v_s_rad", Range::Positive());
  m.rotor_inertia_kg_m2 = c.GetDouble("rotor_inertia_kg_m2", Range::Positive());
  m.viscous_friction_nm_s_rad = c.GetDouble("viscous_friction_nm_s_rad", Range::NonNegative());
  m.coulomb_friction_nm = c.GetDouble("coulomb_friction_nm", Range::NonNegative());
  m.coulomb_smoothing_rad_s = c.GetDouble("coulomb_smoothing_rad_s", Range::Positive());
  c.Finish();
  return m;
}

MotorSpread ReadSpread(const ConfigReader& c) {
  const Range fraction = Range::Closed(0.0, 0.5);
  MotorSpread s;
  s.resistance = c.GetDouble("resistance", fraction);
  s.torque_constant = c.GetDouble("torque_constant", fraction);
  s.friction = c.GetDouble("friction", fraction);
  s.gear_efficiency = c.GetDouble("gear_efficiency", fraction);
  c.Finish();
  return s;
}

DriveControllerParams ReadController(const ConfigReader& c) {
  DriveControllerParams p;
  p.rate_hz = c.GetDouble("rate_hz", Range::Closed(100.0, 100000.0));
  p.kp_v_s_rad = c.GetDouble("kp_v_s_rad", Range::NonNegative());
  p.ki_v_rad = c.GetDouble("ki_v_rad", Range::NonNegative());
  p.supply_voltage_v = c.GetDouble("supply_voltage_v", Range::Positive());
  p.current_limit_a = c.GetDouble("current_limit_a", Range::Positive());
  p.speed_filter_s = c.GetDouble("speed_filter_s", Range::NonNegative());
  c.Finish();
  return p;
}

BodyParams ReadBody(const ConfigReader& c) {
  BodyParams b;
  b.pitch_inertia_kg_m2 = c.GetDouble("pitch_inertia_kg_m2", Range::Positive());
  b.yaw_inertia_kg_m2 = c.GetDouble("yaw_inertia_kg_m2", Range::Positive());
  b.com_height_m = c.GetDouble("com_height_m", Range::Closed(-0.1, 0.1));
  c.Finish();
  return b;
}

ContactParams ReadContact(const ConfigReader& c) {
  ContactParams p;
  p.creep_coefficient_n = c.GetDouble("creep_coefficient_n", Range::Positive());
  p.creep_min_speed_m_s = c.GetDouble("creep_min_speed_m_s", Range::Positive());
  p.rolling_smoothing_m_s = c.GetDouble("rolling_smoothing_m_s", Range::Positive());
  p.lateral_smoothing_m_s = c.GetDouble("lateral_smoothing_m_s", Range::Positive());
  c.Finish();
  return p;
}

RobotConfig ReadRobot(const ConfigReader& c) {
  RobotConfig r;
  r.source_file = c.file();
  r.geometry = ReadGeometry(c.Child("geometry"));
  r.mass_kg = c.GetDouble("mass_kg", Range::Positive());
  r.magnet_force_n = c.GetDouble("magnet_force_n", Range::NonNegative());
  r.wheel_torque_rating_nm = c.GetDouble("wheel_torque_rating_nm", Range::Positive());
  r.friction_coefficient = c.GetDouble("friction_coefficient", Range::Positive());
  r.rolling_resistance = c.GetDouble("rolling_resistance", Range::Closed(0.0, 0.5));
  r.gear_ratio = c.GetDouble("gear_ratio", Range::Positive());
  r.gear_efficiency = c.GetDouble("gear_efficiency", {0.0, 1.0, true, false});
  r.gear_efficiency_smoothing_w = c.GetDouble("gear_efficiency_smoothing_w", Range::Positive());
  r.drivetrain_stiffness_nm_rad = c.GetDouble("drivetrain_stiffness_nm_rad", Range::Positive());
  // The massless-wheel contact solve needs damping in series with the creep (sim/README.md).
  r.drivetrain_damping_nm_s_rad = c.GetDouble("drivetrain_damping_nm_s_rad", Range::Positive());
  const auto signs = c.GetDoubles("motor_sign", kNumWheels, Range::Closed(-1.0, 1.0));
  for (int i = 0; i < kNumWheels; ++i) {
    if (signs[i] != 1.0 && signs[i] != -1.0) {
      c.Fail("motor_sign[" + std::to_string(i) + "]", "must be 1 or -1");
    }
    r.motor_sign[i] = signs[i];
  }
  r.motor = ReadMotor(c.Child("motor"));
  r.spread = ReadSpread(c.Child("spread"));
  r.controller = ReadController(c.Child("controller"));
  r.body = ReadBody(c.Child("body"));
  r.contact = ReadContact(c.Child("contact"));
  r.encoder_counts_per_rev = c.GetDouble("encoder_counts_per_rev", Range::Positive());
  r.current_noise_a = c.GetDouble("current_noise_a", Range::NonNegative());
  c.Finish();
  return r;
}

}  // namespace

RobotConfig LoadRobotConfig(const std::string& path) {
  return ReadRobot(ConfigReader::FromFile(path));
}

RobotConfig ParseRobotConfig(const std::string& yaml, const std::string& origin) {
  return ReadRobot(ConfigReader::FromString(yaml, origin));
}

}  // namespace occ
