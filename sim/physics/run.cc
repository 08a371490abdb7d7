#include "sim/physics/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace occ::sim {

double WheelTorqueFromCurrent(const RobotConfig& robot, int motor, double current_a) {
  const drivetrain::DrivetrainModel model = drivetrain::ModelFromRobot(robot);
  return drivetrain::NominalWheelTorque(robot, drivetrain::ForwardMotor(current_a, motor, model));
}

std::array<double, kNumWheels> EqualTargets(const RobotConfig& robot, double speed_m_s) {
  std::array<double, kNumWheels> t{};
  const drivetrain::DrivetrainModel model = drivetrain::ModelFromRobot(robot);
  for (int i = 0; i < kNumWheels; ++i) t[i] = drivetrain::RimSpeedToMotor(speed_m_s, i, model);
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
  const drivetrain::DrivetrainModel model = drivetrain::ModelFromRobot(robot);
  std::array<double, kNumWheels> t{};
  for (int i = 0; i < kNumWheels; ++i) {
    t[i] = drivetrain::WheelToMotor(sigma_rate, i, model) * (IsFront(i) ? front : rear);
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

ExactPositionDrive::ExactPositionDrive(const Simulator& sim)
    : model_(drivetrain::ModelFromRobot(sim.robot())) {
  const RobotConfig& robot = sim.robot();
  // A quarter of the drive's own slowest pole: the correction loop stays well inside the
  // bandwidth of the speed loop it acts through (about 76 degrees of phase margin for
  // a first-order inner loop).
  gain_1_s_ = 0.25 * DriveHoldPole(robot);
  const Truth t = sim.truth();
  sigma_prev_m_ = 0.5 * (t.s_front_m + t.s_rear_m);
  start_ = sim.body().At(sigma_prev_m_);
  for (int i = 0; i < kNumWheels; ++i) {
    start_angle_rad_[i] = drivetrain::ForwardMotor(sim.sensors().position_rad[i], i, model_);
  }
}

std::array<double, kNumWheels> ExactPositionDrive::Targets(const Simulator& sim, double speed_m_s) {
  const RobotConfig& robot = sim.robot();
  const double r = robot.geometry.wheel_radius_m;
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
    const double geometry = drivetrain::GearUp(travel / r + p.pitch_rad - start_.pitch_rad, model_);
    deviation_rad_[i] = drivetrain::ForwardMotor(sim.sensors().position_rad[i], i, model_) -
                        start_angle_rad_[i] - geometry;
    mean += deviation_rad_[i] / kNumWheels;
  }
  std::array<double, kNumWheels> t{};
  for (int i = 0; i < kNumWheels; ++i) {
    const double own = IsFront(i) ? front : rear;
    const double w = drivetrain::GearUp(own, model_) * sigma_rate +
                     drivetrain::GearUp(lead, model_) * (commanded - sigma_rate) +
                     gain_1_s_ * (mean - deviation_rad_[i]);
    t[i] = drivetrain::ForwardMotor(w, i, model_);
  }
  return t;
}

LoopResult RunLoop(const Simulator& sim, double max_time_s,
                   const std::function<MeasureSample()>& step) {
  LoopResult out;
  const std::array<double, kNumWheels> start = sim.sensors().position_rad;
  const Truth start_truth = sim.truth();
  double best_s = start_truth.s_front_m, best_time = sim.time_s();
  const double t0 = sim.time_s();
  while (sim.time_s() - t0 < max_time_s) {
    out.samples.push_back(step());
    const MeasureSample& m = out.samples.back();
    if (m.s_lead_m > best_s + 1e-4) {
      best_s = m.s_lead_m;
      best_time = m.time_s;
    } else if (m.time_s - best_time > 5.0) {
      out.stalled = true;
      break;
    }
    if (sim.finished()) {
      out.finished = true;
      break;
    }
  }
  out.sim_s = sim.time_s() - t0;
  for (int i = 0; i < kNumWheels; ++i) {
    out.motor_travel_rad[i] = sim.sensors().position_rad[i] - start[i];
  }
  // Net wheel-centre travel along the profile, as the thesis gets d_real from the
  // measured displacement and the obstacle geometry (Table D.1); the ground-truth
  // path_length_m integrates |v| and also counts back-and-forth motion.
  const Truth end_truth = sim.truth();
  out.real_distance_m = 0.5 * (end_truth.s_front_m - start_truth.s_front_m) +
                        0.5 * (end_truth.s_rear_m - start_truth.s_rear_m);
  return out;
}

RunResult RunTrack(Simulator* sim, Drive drive, double speed_m_s, double max_time_s,
                   bool keep_truth) {
  RunResult out;
  const RobotConfig& robot = sim->robot();
  const auto wall0 = std::chrono::steady_clock::now();
  ExactPositionDrive position(*sim);
  LoopResult loop = RunLoop(*sim, max_time_s, [&] {
    const auto targets = drive == Drive::kEqual        ? EqualTargets(robot, speed_m_s)
                         : drive == Drive::kExactRatio ? ExactRatioTargets(*sim, speed_m_s)
                                                       : position.Targets(*sim, speed_m_s);
    const SensorReadings& s = sim->Step(targets);
    const Truth t = sim->truth();
    if (keep_truth) out.truths.push_back(t);
    MeasureSample m;
    m.time_s = t.time_s;
    for (int i = 0; i < kNumWheels; ++i) {
      m.wheel_torque_nm[i] = WheelTorqueFromCurrent(robot, i, s.current_a[i]);
    }
    m.s_lead_m = t.s_front_m;
    m.s_trail_m = t.s_rear_m;
    return m;
  });
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  out.samples = std::move(loop.samples);
  out.motor_travel_rad = loop.motor_travel_rad;
  out.real_distance_m = loop.real_distance_m;
  out.finished = loop.finished;
  out.stalled = loop.stalled;
  out.sim_s = loop.sim_s;
  return out;
}

}  // namespace occ::sim

// ---- The reported wheel torque rebuilt from ground truth, term by term -----------------

namespace occ::sim {
namespace {

// The simulator's smooth sign x / (|x| + s) (simulator.cc: Coulomb friction and the
// gear's power-direction blend).
double SmoothSign(double x, double scale) { return x / (std::abs(x) + scale); }

// Motor speed and acceleration at tick k from central differences of the true motor
// angle (forward sign, relative to the body, d alpha/dt = omega exactly), one-sided at
// the run's ends.
struct RotorMotion {
  double omega_rad_s, accel_rad_s2;
};
RotorMotion RotorMotionAt(const std::vector<Truth>& t, size_t k, int motor) {
  const size_t c = std::clamp<size_t>(k, 1, t.size() - 2);
  const double a0 = t[c - 1].motor_angle_rad[motor], a1 = t[c].motor_angle_rad[motor],
               a2 = t[c + 1].motor_angle_rad[motor];
  const double h0 = t[c].time_s - t[c - 1].time_s, h1 = t[c + 1].time_s - t[c].time_s;
  const double w0 = (a1 - a0) / h0, w1 = (a2 - a1) / h1;
  const double accel = 2.0 * (w1 - w0) / (h0 + h1);
  // The speed at tick k itself (k differs from c only at the ends).
  const double at = t[k].time_s - t[c].time_s;
  return {(a2 - a0) / (h0 + h1) + accel * at, accel};
}

}  // namespace

const char* TorqueTermName(int term) {
  switch (term) {
    case kSpringTerm:
      return "spring";
    case kEfficiencyDirection:
      return "efficiency direction";
    case kNominalReading:
      return "nominal k_t, eta";
    case kMotorFriction:
      return "+ motor friction";
    case kRotorAcceleration:
      return "+ rotor acceleration";
    default:
      return "?";
  }
}

// Derivation (simulator.cc, Derivative()). Motor i, forward sign, with its drawn
// parameters (k_t,i, eta_i, b_i, tau_c,i, J_i), speed omega and spring torque tau_s:
//   J_i omega' = k_t,i I - f_i(omega) - (tau_s / N) eps_i(P),
//   f_i(omega) = b_i omega + tau_c,i omega / (|omega| + omega_s),
//   eps_i(P)   = (1/eta_i + eta_i)/2 + (1/eta_i - eta_i)/2 * P / (|P| + P_s),  P = tau_s omega / N,
// i.e. the motor carries tau_s / (N eta_i) while it drives the wheel (P > 0) and
// tau_s eta_i / N while it is back-driven, blended over P_s (gear_efficiency_smoothing_w).
// The massless wheel adds no inertia, and the current's fast transient is part of I, so
// this is the whole torque balance. The drivetrain reads tau = I k_t N eta with the
// nominal k_t and eta (WheelTorqueFromCurrent, docs/DESIGN.md §8); solving for I:
//   tau = g_i [eps_i tau_s + N f_i(omega) + N J_i omega'],   g_i = eta k_t / k_t,i.
// The partial sums, in order:
//   spring                tau_s
//   efficiency direction  eta_i eps_i tau_s  (= tau_s driving, eta_i^2 tau_s back-driven)
//   nominal k_t, eta      g_i eps_i tau_s    (the reading's constants, not the motor's)
//   + motor friction      + g_i N f_i(omega)
//   + rotor acceleration  + g_i N J_i omega'  (= tau without the current noise)
// omega and omega' come from the true motor angles tick by tick, never from the current.
// What the rebuild cannot follow: the current noise, and the part of omega' that changes
// within a tick (the drives' PI updates at controller.rate_hz, four times per 500 Hz tick,
// step the voltage and with it the current and the rotor acceleration).
std::array<std::vector<MeasureSample>, kNumTorqueTerms> DecomposeReportedTorque(
    const Simulator& sim, const RunResult& run) {
  std::array<std::vector<MeasureSample>, kNumTorqueTerms> out;
  const std::vector<Truth>& t = run.truths;
  if (t.size() < 3 || t.size() != run.samples.size()) return out;
  const RobotConfig& robot = sim.robot();
  const double n = robot.gear_ratio;
  for (auto& terms : out) terms = run.samples;
  for (size_t k = 0; k < t.size(); ++k) {
    for (int i = 0; i < kNumWheels; ++i) {
      const MotorInstance& m = sim.motors()[i];
      const RotorMotion rotor = RotorMotionAt(t, k, i);
      const double tau_s = t[k].spring_torque_nm[i];
      const double power_w = tau_s * rotor.omega_rad_s / n;
      const double eps = 0.5 * (1.0 / m.gear_efficiency + m.gear_efficiency) +
                         0.5 * (1.0 / m.gear_efficiency - m.gear_efficiency) *
                             SmoothSign(power_w, robot.gear_efficiency_smoothing_w);
      const double g =
          robot.gear_efficiency * robot.motor.torque_constant_nm_a / m.torque_constant_nm_a;
      const double friction =
          m.viscous_nm_s_rad * rotor.omega_rad_s +
          m.coulomb_nm * SmoothSign(rotor.omega_rad_s, robot.motor.coulomb_smoothing_rad_s);
      const double sums[kNumTorqueTerms] = {
          tau_s, m.gear_efficiency * eps * tau_s, g * eps * tau_s, g * (eps * tau_s + n * friction),
          g * (eps * tau_s + n * friction + n * m.rotor_inertia_kg_m2 * rotor.accel_rad_s2)};
      for (int term = 0; term < kNumTorqueTerms; ++term) {
        out[term][k].wheel_torque_nm[i] = sums[term];
      }
    }
  }
  return out;
}

}  // namespace occ::sim
// ---- end of the torque decomposition ---------------------------------------------------
