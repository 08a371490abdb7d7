// The robot's numbers, loaded once from config/robot.yaml (docs/DESIGN.md §1).
// Every value is SI; the YAML file gives the source of each one.
#pragma once

#include <array>
#include <string>

namespace occ {

// Wheel / motor order used in every array of the project.
enum Wheel : int { kFrontLeft = 0, kFrontRight = 1, kRearRight = 2, kRearLeft = 3 };
constexpr int kNumWheels = 4;
inline bool IsFront(int wheel) { return wheel == kFrontLeft || wheel == kFrontRight; }
inline bool IsLeft(int wheel) { return wheel == kFrontLeft || wheel == kRearLeft; }

// Gravity at the hull, standard gravity to three digits; the simulator and the calibration's
// models share this one value.
inline constexpr double kGravity_m_s2 = 9.81;

struct Geometry {
  double wheel_radius_m = 0.030;    // r, thesis Table 2.1
  double wheel_distance_m = 0.050;  // a, front-to-rear wheel-centre distance
  double length_m = 0.110;
  double w_front_m = 0.160;  // lateral distance front wheels - COM (track used by planar control)
  double w_rear_m = 0.110;
  double l_front_m = 0.025;  // longitudinal distance front axle - COM
  double l_rear_m = 0.025;
};

// DC motor, motor side. Nominal values; the simulator spreads them per motor.
struct MotorParams {
  double resistance_ohm = 4.1;
  double inductance_h = 230e-6;
  double torque_constant_nm_a = 0.0134;  // k_t
  double back_emf_v_s_rad = 0.0134;      // k_e (= k_t in SI for an ideal motor)
  double rotor_inertia_kg_m2 = 3.8e-7;   // rotor plus first gear stage
  double viscous_friction_nm_s_rad = 1.0e-6;
  double coulomb_friction_nm = 0.4e-3;
  double coulomb_smoothing_rad_s = 2.0;  // Coulomb friction = tau_c * w / (|w| + this)
};

// Relative one-sigma spread of each motor's parameters around the nominal ones.
struct MotorSpread {
  double resistance = 0.05;
  double torque_constant = 0.03;
  double friction = 0.2;
  double gear_efficiency = 0.02;
};

// The motor controllers' own speed loop (one per motor).
struct DriveControllerParams {
  double rate_hz = 2000.0;
  double kp_v_s_rad = 0.05;  // voltage per motor speed error
  double ki_v_rad = 2.0;     // voltage per integrated motor angle error
  double supply_voltage_v = 12.0;
  double current_limit_a = 1.74;  // = 4 N m wheel torque rating at nominal k_t and efficiency
  double speed_filter_s = 0.002;  // first-order filter of the encoder speed estimate
};

// Rigid body beyond the geometry: inertias and where the mass sits.
struct BodyParams {
  double pitch_inertia_kg_m2 = 0.0116;  // about the lateral axis through the COM
  double yaw_inertia_kg_m2 = 0.0716;    // about the plate normal through the COM
  double com_height_m = 0.0;            // COM offset from the wheel-centre line, away from steel
};

// Wheel-steel contact: creep law and the smoothing of sign changes.
struct ContactParams {
  double creep_coefficient_n = 2.0e5;    // traction = C * slip ratio until mu * N
  double creep_min_speed_m_s = 0.001;    // slip ratio = slip speed / sqrt(v^2 + this^2)
  double rolling_smoothing_m_s = 0.001;  // rolling resistance sign regularisation
  double lateral_smoothing_m_s = 0.005;  // lateral skid friction regularisation (turning)
};

struct RobotConfig {
  std::string source_file;
  Geometry geometry;
  double mass_kg = 7.5;
  double magnet_force_n = 400.0;            // per wheel
  double wheel_torque_rating_nm = 4.0;      // per wheel
  double friction_coefficient = 0.5;        // traction saturates at mu * N
  double rolling_resistance = 0.01;         // rolling counter-force / normal force
  double gear_ratio = 198.0 * 16.0 / 12.0;  // motor : wheel = 264
  double gear_efficiency = 0.65;
  double gear_efficiency_smoothing_w = 0.001;  // power scale of the drive/back-drive blend
  double drivetrain_stiffness_nm_rad = 40.0;   // wheel side, gear to wheel
  double drivetrain_damping_nm_s_rad = 0.2;
  std::array<double, kNumWheels> motor_sign{1.0, -1.0, -1.0, 1.0};  // mirrored mounting
  MotorParams motor;
  MotorSpread spread;
  DriveControllerParams controller;
  BodyParams body;
  ContactParams contact;
  double encoder_counts_per_rev = 2048.0;  // motor side, after quadrature
  double current_noise_a = 0.005;          // one sigma
};

// The fastest a motor can turn: its no-load speed at the supply voltage (k_e w = U). The
// motor bridge clamps targets to it and writes it to the drives (0x6080).
inline double MaxMotorSpeed(const RobotConfig& r) {
  return r.controller.supply_voltage_v / r.motor.back_emf_v_s_rad;
}

// Loads and validates `path`; throws ConfigError naming file, key and value.
RobotConfig LoadRobotConfig(const std::string& path);
// Same, from YAML text (tests); `origin` names it in errors.
RobotConfig ParseRobotConfig(const std::string& yaml, const std::string& origin);

}  // namespace occ
