#include "sim/physics/run.h"

#include <chrono>
#include <cmath>

namespace occ::sim {

double WheelTorqueFromCurrent(const RobotConfig& robot, int motor, double current_a) {
  return robot.motor_sign[motor] * current_a * robot.motor.torque_constant_nm_a * robot.gear_ratio *
         robot.gear_efficiency;
}

std::array<double, kNumWheels> EqualTargets(const RobotConfig& robot, double speed_m_s) {
  std::array<double, kNumWheels> t{};
  const double motor = speed_m_s / robot.geometry.wheel_radius_m * robot.gear_ratio;
  for (int i = 0; i < kNumWheels; ++i) t[i] = robot.motor_sign[i] * motor;
  return t;
}

std::array<double, kNumWheels> ExactRatioTargets(const Simulator& sim, double speed_m_s) {
  const RobotConfig& robot = sim.robot();
  const double r = robot.geometry.wheel_radius_m;
  const Truth truth = sim.truth();
  const double sigma_now = sim.body().SigmaForFront(truth.s_front_m);
  const BodyJacobians now = sim.body().JacobiansAt(sigma_now);
  const double sigma_rate_now = truth.speed_m_s / now.ds_front;
  const BodyJacobians j = sim.body().JacobiansAt(sigma_now + 0.5 * sim.tick_s() * sigma_rate_now);
  const double front = j.ds_front / r + j.dpitch;
  const double rear = j.ds_rear / r + j.dpitch;
  const double sigma_rate = speed_m_s / r / std::max(std::abs(front), std::abs(rear));
  std::array<double, kNumWheels> t{};
  for (int i = 0; i < kNumWheels; ++i) {
    t[i] = robot.motor_sign[i] * robot.gear_ratio * sigma_rate * (IsFront(i) ? front : rear);
  }
  return t;
}

double DriveHoldPole(const RobotConfig& robot) {
  // J a'' + b a' + k a = 0 at the motor: b = (kp k_t + k_t k_e) / R + viscous,
  // k = ki k_t / R + k_spring / N^2 (the wheel held by the body).
  const MotorParams& m = robot.motor;
  const DriveControllerParams& c = robot.controller;
  const double n = robot.gear_ratio;
  const double b = (c.kp_v_s_rad + m.back_emf_v_s_rad) * m.torque_constant_nm_a / m.resistance_ohm +
                   m.viscous_friction_nm_s_rad;
  const double k = c.ki_v_rad * m.torque_constant_nm_a / m.resistance_ohm +
                   robot.drivetrain_stiffness_nm_rad / (n * n);
  const double j = m.rotor_inertia_kg_m2;
  const double disc = b * b - 4.0 * j * k;
  // Underdamped: both poles have the real part b / 2J.
  return disc > 0.0 ? (b - std::sqrt(disc)) / (2.0 * j) : b / (2.0 * j);
}

ExactPositionDrive::ExactPositionDrive(const Simulator& sim) {
  const RobotConfig& robot = sim.robot();
  // A quarter of the drive's own slowest pole: the correction loop stays well inside the
  // bandwidth of the speed loop it acts through (about 76 degrees of phase margin for
  // a first-order inner loop).
  gain_1_s_ = 0.25 * DriveHoldPole(robot);
  const Truth t = sim.truth();
  sigma_prev_m_ = 0.5 * (t.s_front_m + t.s_rear_m);
  start_ = sim.body().At(sigma_prev_m_);
  for (int i = 0; i < kNumWheels; ++i) {
    start_angle_rad_[i] = robot.motor_sign[i] * sim.sensors().position_rad[i];
  }
}

std::array<double, kNumWheels> ExactPositionDrive::Targets(const Simulator& sim, double speed_m_s) {
  const RobotConfig& robot = sim.robot();
  const double r = robot.geometry.wheel_radius_m, n = robot.gear_ratio;
  const Truth truth = sim.truth();
  // sigma = (s_front + s_rear) / 2 stays regular where one centre waits (body_table.h).
  const double sigma = 0.5 * (truth.s_front_m + truth.s_rear_m);
  const double sigma_rate = first_ ? 0.0 : (sigma - sigma_prev_m_) / sim.tick_s();
  first_ = false;
  sigma_prev_m_ = sigma;
  // Jacobians half a tick ahead (the targets hold over the coming tick).
  const BodyJacobians j = sim.body().JacobiansAt(sigma + 0.5 * sim.tick_s() * sigma_rate);
  const double front = j.ds_front / r + j.dpitch, rear = j.ds_rear / r + j.dpitch;
  const double lead = std::abs(front) >= std::abs(rear) ? front : rear;
  const double commanded = speed_m_s / r / std::abs(lead);
  const BodyPose p = sim.body().At(sigma);
  double mean = 0.0;
  for (int i = 0; i < kNumWheels; ++i) {
    const double travel =
        IsFront(i) ? p.s_front_m - start_.s_front_m : p.s_rear_m - start_.s_rear_m;
    const double geometry = n * (travel / r + p.pitch_rad - start_.pitch_rad);
    deviation_rad_[i] =
        robot.motor_sign[i] * sim.sensors().position_rad[i] - start_angle_rad_[i] - geometry;
    mean += deviation_rad_[i] / kNumWheels;
  }
  std::array<double, kNumWheels> t{};
  for (int i = 0; i < kNumWheels; ++i) {
    const double own = IsFront(i) ? front : rear;
    const double w = n * own * sigma_rate + n * lead * (commanded - sigma_rate) +
                     gain_1_s_ * (mean - deviation_rad_[i]);
    t[i] = robot.motor_sign[i] * w;
  }
  return t;
}

RunResult RunTrack(Simulator* sim, Drive drive, double speed_m_s, double max_time_s,
                   bool keep_truth) {
  RunResult out;
  const RobotConfig& robot = sim->robot();
  const std::array<double, kNumWheels> start = sim->sensors().position_rad;
  const Truth start_truth = sim->truth();
  double best_s = sim->truth().s_front_m, best_time = sim->time_s();
  const auto wall0 = std::chrono::steady_clock::now();
  const double t0 = sim->time_s();
  ExactPositionDrive position(*sim);
  while (sim->time_s() - t0 < max_time_s) {
    const auto targets = drive == Drive::kEqual        ? EqualTargets(robot, speed_m_s)
                         : drive == Drive::kExactRatio ? ExactRatioTargets(*sim, speed_m_s)
                                                       : position.Targets(*sim, speed_m_s);
    const SensorReadings& s = sim->Step(targets);
    const Truth t = sim->truth();
    MeasureSample m;
    m.time_s = t.time_s;
    for (int i = 0; i < kNumWheels; ++i) {
      m.wheel_torque_nm[i] = WheelTorqueFromCurrent(robot, i, s.current_a[i]);
    }
    m.s_lead_m = t.s_front_m;
    m.s_trail_m = t.s_rear_m;
    out.samples.push_back(m);
    if (keep_truth) out.truths.push_back(t);
    if (t.s_front_m > best_s + 1e-4) {
      best_s = t.s_front_m;
      best_time = t.time_s;
    } else if (t.time_s - best_time > 5.0) {
      out.stalled = true;
      break;
    }
    if (sim->finished()) {
      out.finished = true;
      break;
    }
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  out.sim_s = sim->time_s() - t0;
  for (int i = 0; i < kNumWheels; ++i) {
    out.motor_travel_rad[i] = sim->sensors().position_rad[i] - start[i];
  }
  // Net wheel-centre travel along the profile, as the thesis gets d_real from the
  // measured displacement and the obstacle geometry (Table D.1); the ground-truth
  // path_length_m integrates |v| and also counts back-and-forth motion.
  const Truth end_truth = sim->truth();
  out.real_distance_m = 0.5 * (end_truth.s_front_m - start_truth.s_front_m) +
                        0.5 * (end_truth.s_rear_m - start_truth.s_rear_m);
  return out;
}

}  // namespace occ::sim
