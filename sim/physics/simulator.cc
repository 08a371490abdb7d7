#include "sim/physics/simulator.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace occ::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Flat state vector (integrated as one by the Runge-Kutta step).
enum Index : int {
  kSigma = 0,  // body coordinate (s_front + s_rear) / 2 [m]
  kSigmaDot,
  kYaw,
  kYawRate,
  kAlpha,                 // motor angle relative to body, forward sign [rad] (x4)
  kOmega = kAlpha + 4,    // motor speed [rad/s] (x4)
  kDelta = kOmega + 4,    // spring wind-up, gear output minus wheel [rad] (x4)
  kPath = kDelta + 4,     // ground path of each wheel centre [m] (x4)
  kEnergyIn = kPath + 4,  // accumulated energies [J]
  kEnergyResistive,
  kEnergyFriction,
  kEnergyGear,
  kEnergyDamping,
  kEnergySlip,
  kEnergyRolling,
  kEnergyLateral,
  kStateSize
};
using State = std::array<double, kStateSize>;

// x / sqrt(x^2 + s^2): a smooth sign with slope 1/s at 0.
double Smooth(double x, double scale) { return x / std::sqrt(x * x + scale * scale); }
// x / (|x| + s): a cheaper smooth sign (C1, slope 1/s at 0) for the motor's Coulomb
// friction and the gear's power-direction blend.
double SmoothFast(double x, double scale) { return x / (std::abs(x) + scale); }

// What one evaluation of the equations of motion finds besides the derivative.
struct WheelForces {
  std::array<double, kNumWheels> traction_n{}, rolling_n{}, spring_nm{}, slip_m_s{};
  std::array<double, kNumWheels> current_a{}, ground_speed_m_s{};
  double sigma_ddot = 0.0;
};

constexpr int kGaussianTableBits = 16;

// Constants of the hot loop (reciprocals precomputed). The per-motor ones are one array
// per quantity, indexed by wheel, so that the loops over the four motors in Derivative()
// can run two motors at a time.
using PerWheel = std::array<double, kNumWheels>;
struct Constants {
  double r, inv_r, inv_gear, k, c, c_over_r, r_over_c;
  double creep, creep_speed2, rolling, mu, power_smoothing, coulomb_smoothing;
  double lateral_smoothing, inv_yaw_inertia;
  bool shared_sqrt;  // rolling smoothing == creep minimum speed: one sqrt serves both
  double counts_per_rad, rad_per_count;
  PerWheel inv_resistance, resistance, ke, kt, inv_inertia, viscous, coulomb;
  PerWheel eta_mean, eta_half_gap;  // (1/eta + eta)/2, (1/eta - eta)/2
};

// The per-wheel terms of one evaluation of the equations of motion, filled step by step.
// Most of the time goes into square roots and divisions. The wheels are independent until
// their forces are summed, so each step is a plain loop over the four wheels that the
// compiler runs two wheels at a time. Wheel order FL, FR, RR, RL: 0/1 are the front pair,
// 2/3 the rear pair.
struct WheelTerms {
  PerWheel jac, v, omega;                                        // speeds
  PerWheel inv_speed, creep, inv_compliance, rolling_sign;       // creep law
  PerWheel traction, rolling, slip, spring, windup_rate, power;  // contact
  PerWheel current, factor, friction;                            // motor
  PerWheel lateral{}, v_lateral{};                               // skid, zero unless turning
};

}  // namespace

struct Simulator::Impl {
  RobotConfig robot;
  Track track;
  SimOptions options;
  kin::OffsetPath path;
  BodyTable body;
  std::array<MotorInstance, kNumWheels> motors{};
  Eigen::Vector2d gravity;  // [m/s^2] in the profile frame
  Constants constants{};

  // Per-wheel geometry: Jacobian selector, lateral side (+1 right), lateral and
  // longitudinal offset from the COM.
  std::array<bool, kNumWheels> front{};
  std::array<double, kNumWheels> side{}, lateral_m{}, longitudinal_m{};
  std::array<double, kNumWheels>
      side_lateral_m{};  // side * lateral_m, lever of the traction in yaw

  State x{};
  double plane_x_m = 0.0, plane_y_m = 0.0;  // from the yaw, midpoint rule per substep
  int64_t time_ns = 0;
  int64_t tick_ns = 0, control_ns = 0, substep_ns = 0;
  int64_t next_control_ns = 0;
  double control_s = 0.0, inv_control_s = 0.0;  // drive controller period and 1 / period
  int64_t seq = 0;

  // Drive controllers (forward sign internally).
  std::array<double, kNumWheels> target_rad_s{};  // forward sign
  std::array<double, kNumWheels> voltage_v{};
  std::array<double, kNumWheels> integral_rad{};
  std::array<double, kNumWheels> speed_estimate_rad_s{};
  std::array<double, kNumWheels> last_measured_rad{};
  std::array<int32_t, kNumWheels> status{};
  std::array<bool, kNumWheels> voltage_limited{}, current_limited{};
  bool enabled = true;
  int64_t rejected = 0;

  // Motor currents at the current time and the transient part held over a substep.
  std::array<double, kNumWheels> current_a{};
  std::array<double, kNumWheels> transient_mean_a{};
  std::array<double, kNumWheels> electrical_tau_s{};  // L / R
  std::array<double, kNumWheels> decay{};    // exp(-h R / L) for the substep length decay_h
  double decay_h = -1.0, inv_decay_h = 0.0;  // and 1 / decay_h
  double speed_filter_gain = 1.0;

  std::array<double, kNumWheels> normal_n{};
  bool detached = false;
  WheelForces last;
  double initial_stored_j = 0.0;

  // Sensor noise: a seeded table of standard normal numbers indexed by xorshift64*
  // (a normal_distribution per sample would cost as much as the physics).
  std::vector<double> gaussian_table;
  uint64_t noise_state = 1;
  double NextGaussian() {
    noise_state ^= noise_state >> 12;
    noise_state ^= noise_state << 25;
    noise_state ^= noise_state >> 27;
    const uint64_t r = noise_state * 0x2545F4914F6CDD1DULL;
    return gaussian_table[r >> (64 - kGaussianTableBits)];
  }
  SensorReadings readings;

  Impl(const RobotConfig& r, const Track& t, const SimOptions& o);
  void DrawMotors(std::mt19937_64* rng);
  void PrecomputeConstants();
  double EncoderAngle(int i) const;
  void ControlUpdate();
  void Substep(double h);
  void Derivative(const State& s, State* d, WheelForces* forces) const;
  // The steps of Derivative(), in its order.
  void WheelSpeeds(const State& s, const BodyJacobians& jac, WheelTerms* w) const;
  void CreepCoefficients(WheelTerms* w) const;
  void ContactForces(const State& s, double pitch_rate, WheelTerms* w) const;
  void MotorTerms(WheelTerms* w) const;
  void LateralFriction(double yaw_rate, WheelTerms* w) const;
  void WheelDerivatives(const WheelTerms& w, State* d) const;
  double BodyDerivatives(const State& s, const BodyJacobians& jac, const WheelTerms& w,
                         State* d) const;
  void PowerFlows(const WheelTerms& w, bool turning, State* d) const;
  void UpdateNormalForces();
  double StoredEnergy() const;
  BodyPose pose;  // at the end of the last tick
  void Sample();
};

namespace {

BodyParamsForTable TableParams(const RobotConfig& r) {
  BodyParamsForTable p;
  p.wheel_distance_m = r.geometry.wheel_distance_m;
  p.l_front_m = r.geometry.l_front_m;
  p.l_rear_m = r.geometry.l_rear_m;
  p.com_height_m = r.body.com_height_m;
  p.mass_kg = r.mass_kg;
  p.pitch_inertia_kg_m2 = r.body.pitch_inertia_kg_m2;
  return p;
}

int64_t ToNs(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

}  // namespace

Simulator::Impl::Impl(const RobotConfig& r, const Track& t, const SimOptions& o)
    : robot(r),
      track(t),
      options(o),
      path(kin::ProfileFromSpec(t.spec), r.geometry.wheel_radius_m),
      body(path, TableParams(r), t.start_s_m, std::max(t.end_s_m, t.start_s_m) + 0.05,
           o.table_step_m),
      noise_state(o.seed * 0x9e3779b97f4a7c15ULL + 1) {
  std::mt19937_64 spread_rng(o.seed);
  DrawMotors(&spread_rng);
  std::normal_distribution<double> n01(0.0, 1.0);
  gaussian_table.resize(size_t(1) << kGaussianTableBits);
  for (double& g : gaussian_table) g = n01(spread_rng);
  PrecomputeConstants();
  const double slope = t.slope_deg * kPi / 180.0;
  gravity = kGravity_m_s2 * Eigen::Vector2d(-std::sin(slope), -std::cos(slope));
  for (int i = 0; i < kNumWheels; ++i) {
    front[i] = IsFront(i);
    side[i] = IsLeft(i) ? -1.0 : 1.0;
    lateral_m[i] = front[i] ? r.geometry.w_front_m : r.geometry.w_rear_m;
    longitudinal_m[i] = front[i] ? r.geometry.l_front_m : -r.geometry.l_rear_m;
    side_lateral_m[i] = side[i] * lateral_m[i];
  }
  tick_ns = ToNs(o.tick_s);
  control_ns = ToNs(1.0 / r.controller.rate_hz);
  substep_ns = std::min(ToNs(o.max_substep_s), tick_ns);
  control_s = double(control_ns) * 1e-9;
  inv_control_s = 1.0 / control_s;
  const double tau_f = r.controller.speed_filter_s;
  speed_filter_gain = tau_f > 0 ? 1.0 - std::exp(-control_s / tau_f) : 1.0;
  x.fill(0.0);
  x[kSigma] = body.SigmaForFront(t.start_s_m);
  UpdateNormalForces();
  initial_stored_j = StoredEnergy();
  for (int i = 0; i < kNumWheels; ++i) last_measured_rad[i] = EncoderAngle(i);
  Sample();
}

void Simulator::Impl::DrawMotors(std::mt19937_64* rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  auto factor = [&](double sigma) {
    const double z = std::clamp(n01(*rng), -3.0, 3.0);
    return options.spread ? std::max(0.05, 1.0 + sigma * z) : 1.0;
  };
  const MotorParams& m = robot.motor;
  for (MotorInstance& mi : motors) {
    const double k = factor(robot.spread.torque_constant);
    const double f = factor(robot.spread.friction);
    mi.resistance_ohm = m.resistance_ohm * factor(robot.spread.resistance);
    mi.inductance_h = m.inductance_h;
    mi.torque_constant_nm_a = m.torque_constant_nm_a * k;
    mi.back_emf_v_s_rad = m.back_emf_v_s_rad * k;  // same magnet: k_e and k_t move together
    mi.rotor_inertia_kg_m2 = m.rotor_inertia_kg_m2;
    mi.viscous_nm_s_rad = m.viscous_friction_nm_s_rad * f;
    mi.coulomb_nm = m.coulomb_friction_nm * f;
    mi.gear_efficiency =
        std::min(1.0, robot.gear_efficiency * factor(robot.spread.gear_efficiency));
  }
}

void Simulator::Impl::PrecomputeConstants() {
  Constants& q = constants;
  q.r = robot.geometry.wheel_radius_m;
  q.inv_r = 1.0 / q.r;
  q.inv_gear = 1.0 / robot.gear_ratio;
  q.k = robot.drivetrain_stiffness_nm_rad;
  q.c = robot.drivetrain_damping_nm_s_rad;
  q.c_over_r = q.c / q.r;
  q.r_over_c = q.r / q.c;
  q.creep = robot.contact.creep_coefficient_n;
  q.creep_speed2 = robot.contact.creep_min_speed_m_s * robot.contact.creep_min_speed_m_s;
  q.rolling = robot.rolling_resistance;
  q.mu = robot.friction_coefficient;
  q.power_smoothing = robot.gear_efficiency_smoothing_w;
  q.coulomb_smoothing = robot.motor.coulomb_smoothing_rad_s;
  q.lateral_smoothing = robot.contact.lateral_smoothing_m_s;
  q.inv_yaw_inertia = 1.0 / robot.body.yaw_inertia_kg_m2;
  q.shared_sqrt = robot.contact.rolling_smoothing_m_s == robot.contact.creep_min_speed_m_s;
  q.rad_per_count = 2.0 * kPi / robot.encoder_counts_per_rev;
  q.counts_per_rad = 1.0 / q.rad_per_count;
  for (int i = 0; i < kNumWheels; ++i) {
    const MotorInstance& m = motors[i];
    q.resistance[i] = m.resistance_ohm;
    q.inv_resistance[i] = 1.0 / m.resistance_ohm;
    q.ke[i] = m.back_emf_v_s_rad;
    q.kt[i] = m.torque_constant_nm_a;
    q.inv_inertia[i] = 1.0 / m.rotor_inertia_kg_m2;
    q.viscous[i] = m.viscous_nm_s_rad;
    q.coulomb[i] = m.coulomb_nm;
    q.eta_mean[i] = 0.5 * (1.0 / m.gear_efficiency + m.gear_efficiency);
    q.eta_half_gap[i] = 0.5 * (1.0 / m.gear_efficiency - m.gear_efficiency);
    electrical_tau_s[i] = m.inductance_h / m.resistance_ohm;
  }
}

// Encoder angle, forward sign: counts are taken in the motor's own sign convention.
double Simulator::Impl::EncoderAngle(int i) const {
  const double sign = robot.motor_sign[i];
  const double counts = std::floor(sign * x[kAlpha + i] * constants.counts_per_rad);
  return sign * counts * constants.rad_per_count;
}

// The drives' own loop: speed from encoder differences (first-order filtered), PI to a
// voltage, clipped at the supply and at the voltage that gives the current limit (the
// drive's fast current limiter), with conditional integration as anti-windup.
void Simulator::Impl::ControlUpdate() {
  const DriveControllerParams& c = robot.controller;
  const double dt = control_s, inv_dt = inv_control_s;
  const double filter = speed_filter_gain;
  for (int i = 0; i < kNumWheels; ++i) {
    const double angle = EncoderAngle(i);
    const double raw = (angle - last_measured_rad[i]) * inv_dt;
    last_measured_rad[i] = angle;
    speed_estimate_rad_s[i] += filter * (raw - speed_estimate_rad_s[i]);
    const double target = enabled ? target_rad_s[i] : 0.0;
    const double error = target - speed_estimate_rad_s[i];
    const double unclipped = c.kp_v_s_rad * error + c.ki_v_rad * integral_rad[i];
    const double emf = constants.ke[i] * x[kOmega + i];
    const double drop = constants.resistance[i] * c.current_limit_a;
    const double lo = std::max(-c.supply_voltage_v, emf - drop);
    const double hi = std::min(c.supply_voltage_v, emf + drop);
    const double v = std::clamp(unclipped, std::min(lo, hi), std::max(lo, hi));
    const bool clipped_high = unclipped > v, clipped_low = unclipped < v;
    if (!(clipped_high && error > 0) && !(clipped_low && error < 0)) integral_rad[i] += error * dt;
    voltage_v[i] = v;
    const bool clipped = clipped_high || clipped_low;
    const bool at_supply = std::abs(v) >= c.supply_voltage_v - 1e-12;
    voltage_limited[i] = clipped && at_supply;
    current_limited[i] = clipped && !at_supply;
    // What a CiA 402 drive reports: Operation Enabled while it follows targets.
    status[i] = enabled ? motor_status::kOperationEnabled : 0;
  }
}

// Equations of motion (sim/README.md): massless wheels between the damped spring and the
// creep law (solved in closed form), motors with the quasi-static current plus the
// transient held for this substep, the body's generalised coordinate sigma and the yaw.
void Simulator::Impl::Derivative(const State& s, State* d, WheelForces* out) const {
  const BodyJacobians jac = body.JacobiansAt(s[kSigma]);
  const bool turning = s[kYawRate] != 0.0;
  WheelTerms w;
  // Ground speed of each wheel centre and speed of each motor.
  WheelSpeeds(s, jac, &w);
  // The creep law's coefficient at those speeds and the rolling resistance's sign.
  CreepCoefficients(&w);
  // Traction, slip and spring torque of the massless wheel, in closed form.
  ContactForces(s, jac.dpitch * s[kSigmaDot], &w);
  // Motor current, gear efficiency factor and friction.
  MotorTerms(&w);
  // Lateral skid friction while turning.
  if (turning) LateralFriction(s[kYawRate], &w);
  // Motor angles and speeds, spring wind-up and wheel paths.
  WheelDerivatives(w, d);
  // The body's sigma and yaw.
  const double sigma_ddot = BodyDerivatives(s, jac, w, d);
  // The power flows that the energy balance integrates.
  PowerFlows(w, turning, d);
  if (out != nullptr) {
    out->traction_n = w.traction;
    out->rolling_n = w.rolling;
    out->spring_nm = w.spring;
    out->slip_m_s = w.slip;
    out->current_a = w.current;
    out->ground_speed_m_s = w.v;
    out->sigma_ddot = sigma_ddot;
  }
}

void Simulator::Impl::WheelSpeeds(const State& s, const BodyJacobians& jac, WheelTerms* w) const {
  const double sd = s[kSigmaDot], yaw_rate = s[kYawRate];
  w->jac = {jac.ds_front, jac.ds_front, jac.ds_rear, jac.ds_rear};
  for (int i = 0; i < kNumWheels; ++i) {
    w->v[i] = w->jac[i] * sd + side_lateral_m[i] * yaw_rate;
    w->omega[i] = s[kOmega + i];
  }
}

// Creep: traction = C * slip / sqrt(v^2 + v_min^2), saturating at mu * N.
void Simulator::Impl::CreepCoefficients(WheelTerms* w) const {
  const Constants& q = constants;
  for (int i = 0; i < kNumWheels; ++i) {
    w->inv_speed[i] = 1.0 / std::sqrt(w->v[i] * w->v[i] + q.creep_speed2);
    w->creep[i] = q.creep * w->inv_speed[i];
    w->inv_compliance[i] = 1.0 / (q.r * w->creep[i] + q.c_over_r);
  }
  if (q.shared_sqrt) {
    for (int i = 0; i < kNumWheels; ++i) w->rolling_sign[i] = w->v[i] * w->inv_speed[i];
  } else {
    for (int i = 0; i < kNumWheels; ++i) {
      w->rolling_sign[i] = Smooth(w->v[i], robot.contact.rolling_smoothing_m_s);
    }
  }
}

// The massless wheel between the damped spring and the contact: the spring's torque equals
// the contact's, the slip follows, and a traction above mu * N saturates.
void Simulator::Impl::ContactForces(const State& s, double pitch_rate, WheelTerms* w) const {
  const Constants& q = constants;
  for (int i = 0; i < kNumWheels; ++i) {
    const double normal = normal_n[i];
    w->rolling[i] = q.rolling * normal * w->rolling_sign[i];
    const double a =
        q.k * s[kDelta + i] + q.c * (w->omega[i] * q.inv_gear - pitch_rate - w->v[i] * q.inv_r);
    w->slip[i] = (a - q.r * w->rolling[i]) * w->inv_compliance[i];
    w->traction[i] = w->creep[i] * w->slip[i];
    const double limit = q.mu * normal;
    if (std::abs(w->traction[i]) > limit) {
      w->traction[i] = std::copysign(limit, w->slip[i]);
      w->slip[i] = (a - q.r * (w->traction[i] + w->rolling[i])) * q.r_over_c;
    }
    w->spring[i] = q.r * (w->traction[i] + w->rolling[i]);
    const double wheel_rate = (w->v[i] + w->slip[i]) * q.inv_r + pitch_rate;
    w->windup_rate[i] = w->omega[i] * q.inv_gear - wheel_rate;
    w->power[i] = w->spring[i] * w->omega[i] * q.inv_gear;  // > 0: the motor drives the wheel
  }
}

// Motor: current, gear efficiency in both power directions (blended smoothly around zero
// power), friction.
void Simulator::Impl::MotorTerms(WheelTerms* w) const {
  const Constants& q = constants;
  for (int i = 0; i < kNumWheels; ++i) {
    w->current[i] =
        (voltage_v[i] - q.ke[i] * w->omega[i]) * q.inv_resistance[i] + transient_mean_a[i];
    w->factor[i] = q.eta_mean[i] + q.eta_half_gap[i] * SmoothFast(w->power[i], q.power_smoothing);
    w->friction[i] =
        q.viscous[i] * w->omega[i] + q.coulomb[i] * SmoothFast(w->omega[i], q.coulomb_smoothing);
  }
}

// Lateral skid friction while turning: both wheels of a pair have the same lateral speed.
void Simulator::Impl::LateralFriction(double yaw_rate, WheelTerms* w) const {
  const Constants& q = constants;
  for (int i = 0; i < kNumWheels; ++i) w->v_lateral[i] = yaw_rate * longitudinal_m[i];
  const double front_lat = Smooth(w->v_lateral[0], q.lateral_smoothing);
  const double rear_lat = Smooth(w->v_lateral[2], q.lateral_smoothing);
  for (int i = 0; i < kNumWheels; ++i) {
    w->lateral[i] = -q.mu * normal_n[i] * (i < 2 ? front_lat : rear_lat);
  }
}

void Simulator::Impl::WheelDerivatives(const WheelTerms& w, State* d) const {
  const Constants& q = constants;
  for (int i = 0; i < kNumWheels; ++i) {
    const double load = w.spring[i] * q.inv_gear * w.factor[i];
    (*d)[kAlpha + i] = w.omega[i];
    (*d)[kOmega + i] = (q.kt[i] * w.current[i] - w.friction[i] - load) * q.inv_inertia[i];
    (*d)[kDelta + i] = w.windup_rate[i];
    (*d)[kPath + i] = std::abs(w.v[i]);
  }
}

// Generalised forces on sigma (gravity, traction, spring reaction on the pitch) and on the
// yaw; returns sigma's acceleration.
double Simulator::Impl::BodyDerivatives(const State& s, const BodyJacobians& jac,
                                        const WheelTerms& w, State* d) const {
  const double sd = s[kSigmaDot], yaw_rate = s[kYawRate];
  double q_sigma = robot.mass_kg * gravity.dot(jac.dcom);
  double q_yaw = 0.0;
  for (int i = 0; i < kNumWheels; ++i) {
    q_sigma += w.traction[i] * w.jac[i] + jac.dpitch * w.spring[i];
    q_yaw += w.traction[i] * side_lateral_m[i];
    if (yaw_rate != 0.0) q_yaw += longitudinal_m[i] * w.lateral[i];
  }
  const double sigma_ddot = (q_sigma - 0.5 * jac.dmass_kg_m * sd * sd) * jac.inv_mass_1_kg;
  (*d)[kSigma] = sd;
  (*d)[kSigmaDot] = sigma_ddot;
  (*d)[kYaw] = yaw_rate;
  (*d)[kYawRate] = q_yaw * constants.inv_yaw_inertia;
  return sigma_ddot;
}

void Simulator::Impl::PowerFlows(const WheelTerms& w, bool turning, State* d) const {
  const Constants& q = constants;
  double p_in = 0, p_res = 0, p_fric = 0, p_gear = 0, p_damp = 0, p_slip = 0, p_roll = 0, p_lat = 0;
  for (int i = 0; i < kNumWheels; ++i) {
    if (turning) p_lat -= w.lateral[i] * w.v_lateral[i];
    p_in += voltage_v[i] * w.current[i];
    p_res += q.resistance[i] * w.current[i] * w.current[i];
    p_fric += w.friction[i] * w.omega[i];
    p_gear += w.power[i] * (w.factor[i] - 1.0);
    p_damp += q.c * w.windup_rate[i] * w.windup_rate[i];
    p_slip += w.traction[i] * w.slip[i];
    p_roll += w.rolling[i] * (w.v[i] + w.slip[i]);
  }
  (*d)[kEnergyIn] = p_in;
  (*d)[kEnergyResistive] = p_res;
  (*d)[kEnergyFriction] = p_fric;
  (*d)[kEnergyGear] = p_gear;
  (*d)[kEnergyDamping] = p_damp;
  (*d)[kEnergySlip] = p_slip;
  (*d)[kEnergyRolling] = p_roll;
  (*d)[kEnergyLateral] = p_lat;
}

// Normal force per wheel = magnet force + the constraint reaction that keeps the pair on
// the steel, from the body's Newton-Euler equations (force and moment about the COM) with
// the traction and acceleration of the last evaluation; left and right share a pair's load.
void Simulator::Impl::UpdateNormalForces() {
  pose = body.At(x[kSigma]);
  const BodyPose& p = pose;
  const double r = robot.geometry.wheel_radius_m;
  const double sd = x[kSigmaDot], sdd = last.sigma_ddot;
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
  };
  double f_front = 0, f_rear = 0, moment_rolling = 0;
  for (int i = 0; i < kNumWheels; ++i) {
    (front[i] ? f_front : f_rear) += last.traction_n[i];
    moment_rolling += r * last.rolling_n[i];
  }
  const Eigen::Vector2d q_front = p.p_front - r * p.n_front, q_rear = p.p_rear - r * p.n_rear;
  const Eigen::Vector2d accel = p.dcom * sdd + p.ddcom * sd * sd;
  const double pitch_accel = p.dpitch * sdd + p.ddpitch * sd * sd;
  const Eigen::Vector2d force =
      robot.mass_kg * (accel - gravity) - f_front * p.t_front - f_rear * p.t_rear;
  const double moment = robot.body.pitch_inertia_kg_m2 * pitch_accel -
                        cross(q_front - p.com, f_front * p.t_front) -
                        cross(q_rear - p.com, f_rear * p.t_rear) - moment_rolling;
  // Least squares of [n_f n_b; m_f m_b] * [lf lb] = [force; moment / a] (consistent up
  // to the lag of the traction by one substep).
  const double scale = 1.0 / robot.geometry.wheel_distance_m;
  Eigen::Matrix<double, 3, 2> a;
  a.col(0) << p.n_front, scale * cross(q_front - p.com, p.n_front);
  a.col(1) << p.n_rear, scale * cross(q_rear - p.com, p.n_rear);
  Eigen::Vector3d b;
  b << force, scale * moment;
  const Eigen::Vector2d lambda = (a.transpose() * a).ldlt().solve(a.transpose() * b);
  for (int i = 0; i < kNumWheels; ++i) {
    const double n = robot.magnet_force_n + 0.5 * (front[i] ? lambda(0) : lambda(1));
    if (n < 0.0) detached = true;
    normal_n[i] = std::max(0.0, n);
  }
}

// One substep of length h with the drive voltages held: the current's fast electrical
// transient (L/R ~ 56 us) is integrated exactly, the rest by Runge-Kutta.
void Simulator::Impl::Substep(double h) {
  std::array<double, kNumWheels> transient0{};
  if (h != decay_h) {
    for (int i = 0; i < kNumWheels; ++i) {
      decay[i] = std::exp(-h * motors[i].resistance_ohm / motors[i].inductance_h);
    }
    decay_h = h;
    inv_decay_h = 1.0 / h;
  }
  const double inv_h = inv_decay_h;
  const Constants& q = constants;
  double extra_resistive = 0.0;
  for (int i = 0; i < kNumWheels; ++i) {
    const double tau = electrical_tau_s[i];
    const double quasi = (voltage_v[i] - q.ke[i] * x[kOmega + i]) * q.inv_resistance[i];
    transient0[i] = current_a[i] - quasi;
    transient_mean_a[i] = transient0[i] * tau * (1.0 - decay[i]) * inv_h;
    // Exact integral of R * i_tr^2 minus what the held mean puts into the RK accumulator.
    const double d2 = transient0[i] * transient0[i];
    extra_resistive += q.resistance[i] * (d2 * 0.5 * tau * (1.0 - decay[i] * decay[i]) -
                                          transient_mean_a[i] * transient_mean_a[i] * h);
  }
  State k1, k2, k3, k4, tmp;
  Derivative(x, &k1, &last);
  if (options.integrator_order == 4) {
    for (int j = 0; j < kStateSize; ++j) tmp[j] = x[j] + 0.5 * h * k1[j];
    Derivative(tmp, &k2, nullptr);
    for (int j = 0; j < kStateSize; ++j) tmp[j] = x[j] + 0.5 * h * k2[j];
    Derivative(tmp, &k3, nullptr);
    for (int j = 0; j < kStateSize; ++j) tmp[j] = x[j] + h * k3[j];
    Derivative(tmp, &k4, nullptr);
    for (int j = 0; j < kStateSize; ++j) {
      x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
  } else {
    for (int j = 0; j < kStateSize; ++j) tmp[j] = x[j] + h * k1[j];
    Derivative(tmp, &k2, nullptr);
    for (int j = 0; j < kStateSize; ++j) x[j] += 0.5 * h * (k1[j] + k2[j]);
  }
  x[kEnergyResistive] += extra_resistive;

  for (int i = 0; i < kNumWheels; ++i) {
    const double quasi = (voltage_v[i] - q.ke[i] * x[kOmega + i]) * q.inv_resistance[i];
    current_a[i] = quasi + transient0[i] * decay[i];
  }
}

double Simulator::Impl::StoredEnergy() const {
  const BodyPose p = body.At(x[kSigma]);
  double e = 0.5 * p.mass_kg * x[kSigmaDot] * x[kSigmaDot] +
             0.5 * robot.body.yaw_inertia_kg_m2 * x[kYawRate] * x[kYawRate] -
             robot.mass_kg * gravity.dot(p.com);
  for (int i = 0; i < kNumWheels; ++i) {
    const MotorInstance& m = motors[i];
    e += 0.5 * m.rotor_inertia_kg_m2 * x[kOmega + i] * x[kOmega + i] +
         0.5 * robot.drivetrain_stiffness_nm_rad * x[kDelta + i] * x[kDelta + i] +
         0.5 * m.inductance_h * current_a[i] * current_a[i];
  }
  return e;
}

void Simulator::Impl::Sample() {
  readings.utime_us = time_ns / 1000;
  readings.seq = seq;
  const double per_count = constants.rad_per_count;
  for (int i = 0; i < kNumWheels; ++i) {
    const double sign = robot.motor_sign[i];
    readings.position_rad[i] =
        std::floor(sign * x[kAlpha + i] * constants.counts_per_rad) * per_count;
    readings.velocity_rad_s[i] = sign * speed_estimate_rad_s[i];
    const double noise = options.sensor_noise ? robot.current_noise_a * NextGaussian() : 0;
    readings.current_a[i] = sign * current_a[i] + noise;
    readings.voltage_v[i] = sign * voltage_v[i];
    readings.status[i] = status[i];
  }
}

Simulator::Simulator(const RobotConfig& robot, const Track& track, const SimOptions& options)
    : impl_(std::make_unique<Impl>(robot, track, options)) {}

Simulator::~Simulator() = default;

const SensorReadings& Simulator::Step(const std::array<double, kNumWheels>& target, bool enable) {
  Impl& s = *impl_;
  bool finite = true;
  for (double t : target) finite = finite && std::isfinite(t);
  if (finite) {
    for (int i = 0; i < kNumWheels; ++i) s.target_rad_s[i] = s.robot.motor_sign[i] * target[i];
  } else {
    ++s.rejected;
  }
  s.enabled = enable;
  const int64_t end_ns = s.time_ns + s.tick_ns;
  const double yaw0 = s.x[kYaw];
  while (s.time_ns < end_ns) {
    if (s.time_ns >= s.next_control_ns) {
      s.ControlUpdate();
      s.next_control_ns += s.control_ns;
    }
    const int64_t h_ns =
        std::min({s.substep_ns, s.next_control_ns - s.time_ns, end_ns - s.time_ns});
    s.Substep(double(h_ns) * 1e-9);
    s.time_ns += h_ns;
  }
  // Position on the plate (turning model): midpoint heading over the tick.
  const double front0 = s.pose.s_front_m;
  s.UpdateNormalForces();  // also refreshes s.pose
  const double yaw_mid = 0.5 * (yaw0 + s.x[kYaw]), travelled = s.pose.s_front_m - front0;
  s.plane_x_m += travelled * std::cos(yaw_mid);
  s.plane_y_m += travelled * std::sin(yaw_mid);
  ++s.seq;
  s.Sample();
  return s.readings;
}

const SensorReadings& Simulator::sensors() const { return impl_->readings; }

Truth Simulator::truth() const {
  const Impl& s = *impl_;
  const BodyPose p = s.body.At(s.x[kSigma]);
  WheelForces f;
  State d;
  s.Derivative(s.x, &d, &f);
  Truth t;
  t.time_s = double(s.time_ns) * 1e-9;
  t.x_m = p.p_front.x();
  t.y_m = p.p_front.y();
  t.pitch_rad = p.pitch_rad;
  t.s_front_m = p.s_front_m;
  t.s_rear_m = p.s_rear_m;
  t.speed_m_s = p.ds_front * s.x[kSigmaDot];
  t.path_length_m = 0.0;
  for (int i = 0; i < kNumWheels; ++i) {
    t.wheel_path_m[i] = s.x[kPath + i];
    t.path_length_m += 0.25 * s.x[kPath + i];
    // Wheel angle relative to the body = gear output angle minus the spring wind-up.
    t.wheel_angle_rad[i] = s.x[kAlpha + i] / s.robot.gear_ratio - s.x[kDelta + i];
    const double v = f.ground_speed_m_s[i];
    const double rim = v + f.slip_m_s[i];
    const double scale = std::max({std::abs(rim), std::abs(v), 1e-9});
    t.wheel_slip[i] = f.slip_m_s[i] / scale;
    t.spring_torque_nm[i] = f.spring_nm[i];
    t.normal_force_n[i] = s.normal_n[i];
    t.traction_force_n[i] = f.traction_n[i];
    t.motor_current_a[i] = s.current_a[i];
    t.motor_angle_rad[i] = s.x[kAlpha + i];
  }
  t.current_limited = s.current_limited;
  t.voltage_limited = s.voltage_limited;
  t.yaw_rad = s.x[kYaw];
  t.yaw_rate_rad_s = s.x[kYawRate];
  t.plane_x_m = s.plane_x_m;
  t.plane_y_m = s.plane_y_m;
  t.detached = s.detached;
  return t;
}

EnergyBalance Simulator::energy() const {
  const Impl& s = *impl_;
  EnergyBalance e;
  e.in_j = s.x[kEnergyIn];
  e.resistive_j = s.x[kEnergyResistive];
  e.motor_friction_j = s.x[kEnergyFriction];
  e.gear_j = s.x[kEnergyGear];
  e.spring_damping_j = s.x[kEnergyDamping];
  e.slip_j = s.x[kEnergySlip];
  e.rolling_j = s.x[kEnergyRolling];
  e.lateral_j = s.x[kEnergyLateral];
  e.stored_j = s.StoredEnergy() - s.initial_stored_j;
  const BodyPose p0 = s.body.At(s.body.SigmaForFront(s.track.start_s_m));
  const BodyPose p = s.body.At(s.x[kSigma]);
  e.gravity_j = -s.robot.mass_kg * s.gravity.dot(p.com - p0.com);
  return e;
}

double Simulator::time_s() const { return double(impl_->time_ns) * 1e-9; }
double Simulator::tick_s() const { return double(impl_->tick_ns) * 1e-9; }
int64_t Simulator::rejected_commands() const { return impl_->rejected; }
bool Simulator::finished() const { return impl_->pose.s_rear_m >= impl_->track.end_s_m; }
const std::array<MotorInstance, kNumWheels>& Simulator::motors() const { return impl_->motors; }
const kin::OffsetPath& Simulator::path() const { return impl_->path; }
const BodyTable& Simulator::body() const { return impl_->body; }
const RobotConfig& Simulator::robot() const { return impl_->robot; }
const Track& Simulator::track() const { return impl_->track; }

}  // namespace occ::sim
