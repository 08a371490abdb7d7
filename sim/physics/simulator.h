// Physics of the magnetic-wheel robot on a plate profile, behind the same readings the
// motor bridge publishes (docs/DESIGN.md §6). No LCM inside: tests and the CAN drive emulator
// step it directly.
//
//   motor targets (motor side, motor sign) --> 4 drive controllers (PI, own rate,
//   voltage and current limits) --> 4 DC motors (R, L, k_e, k_t, rotor, friction)
//   --> gear N with efficiency --> torsional spring --> massless wheel --> creep-law
//   contact (mu * N, rolling resistance) --> rigid body with one DOF along the profile
//   (+ coarse skid-steer yaw) --> encoder / current / voltage readings and ground truth.
//
// Equations, assumptions and parameters: sim/README.md.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <random>

#include "common/motor_status.h"
#include "common/robot_config.h"
#include "kinematics/profile.h"
#include "sim/physics/body_table.h"
#include "sim/physics/track.h"

namespace occ::sim {

// Motor status bits in motor_state_t.status (what the drives report).
inline constexpr int32_t kStatusEnabled = 1 << 0;         // operation enabled, tracking target
inline constexpr int32_t kStatusVoltageLimited = 1 << 1;  // PI output clipped at the supply
inline constexpr int32_t kStatusCurrentLimited = 1 << 2;  // PI output clipped at the current limit
inline constexpr int32_t kStatusTargetRejected = 1
                                                 << 3;  // last target was non-finite, held previous

// One tick of the four drives, exactly as the motor bridge publishes it: motor side,
// motor sign convention (right motors mirrored), order FL, FR, RR, RL.
struct SensorReadings {
  int64_t utime_us = 0;  // simulated time of the tick
  int64_t seq = 0;
  std::array<double, kNumWheels> position_rad{};
  std::array<double, kNumWheels> velocity_rad_s{};
  std::array<double, kNumWheels> current_a{};
  std::array<double, kNumWheels> voltage_v{};
  std::array<int32_t, kNumWheels> status{};  // src/common/motor_status.h bits
};

// Ground truth; per-wheel values positive = forward (wheel side).
struct Truth {
  double time_s = 0.0;
  double x_m = 0.0, y_m = 0.0;  // front wheel centre in the profile plane
  double pitch_rad = 0.0;
  double s_front_m = 0.0, s_rear_m = 0.0;
  double speed_m_s = 0.0;  // front centre along the path
  double path_length_m = 0.0;
  std::array<double, kNumWheels> wheel_path_m{};
  std::array<double, kNumWheels> wheel_angle_rad{};  // relative to the body
  std::array<double, kNumWheels> wheel_slip{};
  std::array<double, kNumWheels> spring_torque_nm{};
  std::array<double, kNumWheels> normal_force_n{};
  std::array<double, kNumWheels> traction_force_n{};
  std::array<double, kNumWheels> motor_current_a{};
  std::array<double, kNumWheels> motor_angle_rad{};  // forward sign, true (unquantised)
  std::array<bool, kNumWheels> current_limited{};    // drive output clipped at the current limit
  std::array<bool, kNumWheels> voltage_limited{};    // drive output clipped at the supply
  double yaw_rad = 0.0, yaw_rate_rad_s = 0.0;
  double plane_x_m = 0.0, plane_y_m = 0.0;
  bool detached = false;
};

// Energy since the start [J]: in = out + losses + stored, closing up to integration error.
struct EnergyBalance {
  double in_j = 0.0;  // electrical energy delivered at the motor terminals
  double resistive_j = 0.0, motor_friction_j = 0.0, gear_j = 0.0, spring_damping_j = 0.0;
  double slip_j = 0.0, rolling_j = 0.0, lateral_j = 0.0;
  double stored_j = 0.0;   // change of kinetic + gravity + spring + inductor energy
  double gravity_j = 0.0;  // part of stored: potential energy gained
  double loss_j() const {
    return resistive_j + motor_friction_j + gear_j + spring_damping_j + slip_j + rolling_j +
           lateral_j;
  }
  double residual_j() const { return in_j - loss_j() - stored_j; }
};

// One motor's drawn parameters (nominal values spread per the robot file).
struct MotorInstance {
  double resistance_ohm, inductance_h, torque_constant_nm_a, back_emf_v_s_rad;
  double rotor_inertia_kg_m2, viscous_nm_s_rad, coulomb_nm, gear_efficiency;
};

struct SimOptions {
  double tick_s = 0.002;          // one Step(); default 500 Hz, the CAN default
  double max_substep_s = 0.0005;  // integration substep (also split at controller updates)
  int integrator_order = 2;       // 2: Heun, 4: classic Runge-Kutta
  double table_step_m = 1e-4;     // body table resolution in sigma
  uint64_t seed = 1;              // per-motor spread and sensor noise
  bool spread = true;             // false: every motor nominal (tests of symmetry)
  bool sensor_noise = true;
};

class Simulator {
 public:
  // Throws kin::ProfileError / ConfigError at construction only.
  Simulator(const RobotConfig& robot, const Track& track, const SimOptions& options);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Advances one tick with these motor speed targets (motor side, motor sign convention,
  // rad/s, as in motor_cmd_t) and returns the readings at the tick's end. A target set
  // with a non-finite value is rejected and counted (rejected_commands()); the drives keep
  // their previous targets. enable = false: the drives hold zero speed (status without
  // kOperationEnabled).
  const SensorReadings& Step(const std::array<double, kNumWheels>& motor_target_rad_s,
                             bool enable = true);

  const SensorReadings& sensors() const;
  Truth truth() const;
  EnergyBalance energy() const;
  double time_s() const;
  double tick_s() const;
  int64_t rejected_commands() const;
  // The rear wheel centre has passed the track's end.
  bool finished() const;
  const std::array<MotorInstance, kNumWheels>& motors() const;
  const kin::OffsetPath& path() const;
  const BodyTable& body() const;
  const RobotConfig& robot() const;
  const Track& track() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace occ::sim
