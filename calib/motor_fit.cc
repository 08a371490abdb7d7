#include "calib/motor_fit.h"

#include <ceres/ceres.h>
#include <ceres/covariance.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "calib/solver_util.h"
#include "common/motor_status.h"

namespace occ::calib {
namespace {

constexpr double kPi = 3.14159265358979323846;
const char* const kNames[kNumWheels] = {"FL", "FR", "RR", "RL"};

// Excitation a constant needs before it is fitted (calib/README.md explains each).
constexpr double kMinSpeedSpanRadS = 200.0;  // back-EMF; friction (viscous vs Coulomb)
constexpr double kMinCurrentStdA = 0.02;     // resistance
constexpr double kMinAccelRadS2 = 30.0;      // inertia: windows accelerating at least this
constexpr size_t kMinWindows = 20;
constexpr size_t kMinAccelWindows = 20;
constexpr double kSteadyAccelRadS2 = 30.0;  // segment kinds, by window acceleration
constexpr double kRampAccelRadS2 = 400.0;

struct Sample {
  double t_s, voltage_v, current_a, speed_rad_s;
  double fight_nm;   // load from the other wheels through the springs (README), motor side
  bool near_supply;  // the drive's output within the supply margin (SupplyMargin)
};
struct Window {
  double t_s, mean_current_a, mean_speed_rad_s, mean_shape, accel_rad_s2, mean_fight_nm;
  double mean_smoothing_nm;
};

// The functors are the one definition of the models: the solver, the residual RMS and
// the report's predictions all evaluate them.
ElectricalResidual ElectricalOf(const Sample& s, double inv_sigma) {
  return {s.voltage_v, s.current_a, s.speed_rad_s, inv_sigma};
}
MechanicalResidual MechanicalOf(const Window& w, double inv_sigma) {
  return {w.mean_current_a, w.mean_speed_rad_s,  w.mean_shape, w.accel_rad_s2,
          w.mean_fight_nm,  w.mean_smoothing_nm, inv_sigma};
}

// The part of a motor's load at speed w [rad/s, motor side] that the model's sign
// regularisations add to tau_c w / (|w| + w_s) + fight (calib/README.md, "Mechanical").
// The effective Coulomb friction is the motor's own plus the wheel's reflected rolling
// resistance tau_r = r mu_r N / (N_gear eta), and the latter has its own regularisation,
// v / sqrt(v^2 + v_s^2) in the wheel's ground speed v = w r / N_gear: with tau_r from the
// robot file, the difference of the two shapes times tau_r is known. The gear passes
// the wheel torque tau_w with the factor (1/eta + eta)/2 + (1/eta - eta)/2 P / (|P| + P_s)
// of its power P = tau_w w / N_gear, where the model has the sharp switch between 1/eta
// (driving, as on flat ground) and eta: the difference, -(1/eta - eta)/2 sgn(P) P_s /
// (|P| + P_s) times tau_w / N_gear, is known too, with tau_w = N_gear eta (tau_r's shape
// + fight) the wheel torque the model says.
double SmoothingLoad(const RobotConfig& robot, double speed_rad_s, double fight_nm) {
  const double gear = robot.gear_ratio, eta = robot.gear_efficiency;
  const double r = robot.geometry.wheel_radius_m;
  const double normal = robot.magnet_force_n + robot.mass_kg * 9.81 / kNumWheels;
  const double rolling_nm = robot.rolling_resistance * normal * r / (gear * eta);
  const double v = speed_rad_s * r / gear, vs = robot.contact.rolling_smoothing_m_s;
  const double rolling_shape = vs > 0 ? v / std::sqrt(v * v + vs * vs) : (v > 0) - (v < 0);
  const double motor_shape =
      speed_rad_s / (std::abs(speed_rad_s) + robot.motor.coulomb_smoothing_rad_s);
  const double wheel_nm = gear * eta * (rolling_nm * rolling_shape + fight_nm);
  const double power = wheel_nm * speed_rad_s / gear;
  const double ps = robot.gear_efficiency_smoothing_w;
  const double blend = power == 0.0 ? 0.0
                                    : -0.5 * (1.0 / eta - eta) * std::copysign(1.0, power) * ps /
                                          (std::abs(power) + ps);
  return rolling_nm * (rolling_shape - motor_shape) + wheel_nm / gear * blend;
}

// The first pass's residual sigma: the robot file's current noise (0.005 A if it has none)
// in the mean of a window of `ticks` samples; the second pass uses the first's RMS.
double WindowNoise(const RobotConfig& nominal, int ticks) {
  const double noise = nominal.current_noise_a > 0 ? nominal.current_noise_a : 0.005;
  return noise / std::sqrt(double(std::max(1, ticks)));
}

// How close to the supply a recorded drive output may come before the drive is taken to
// have clipped (calib/README.md, "Excitation rules"). The log holds the output of one of
// the drive's control steps per tick (2 kHz against 500 Hz); between its steps the PI
// output moves by kp times the change of its speed estimate, which the encoder quantises
// to one count per control period, q = 2 pi rate / counts (6.1 rad/s with the defaults).
// kp q (0.31 V) is the most one count moves the proportional term even unfiltered, above
// the 0.1 V the recorded output moves between ticks below the supply: a tick further than
// that from the supply had no clipped control step.
double SupplyMargin(const RobotConfig& robot) {
  const DriveControllerParams& c = robot.controller;
  return c.kp_v_s_rad * 2.0 * kPi * c.rate_hz / robot.encoder_counts_per_rev;
}

bool Usable(const occ::motor_state_t& m, int i) {
  const int32_t bad = motor_status::kFault | motor_status::kHeartbeatLost | motor_status::kNoData |
                      motor_status::kNotReady | motor_status::kBusError;
  return (m.status[i] & motor_status::kOperationEnabled) != 0 && (m.status[i] & bad) == 0 &&
         std::isfinite(m.position_rad[i]) && std::isfinite(m.current_a[i]) &&
         std::isfinite(m.voltage_v[i]);
}

// Samples and windows of motor i over every run. A sample needs its neighbours (central
// difference); a window needs W + 1 consecutive samples on one side of zero, above the
// minimum speed.
void Extract(const std::vector<RunData>& runs, int i, const MotorFitOptions& o,
             const RobotConfig& robot, std::vector<Sample>* samples, std::vector<Window>* windows,
             size_t* supply_windows) {
  const double supply_limit_v = robot.controller.supply_voltage_v - SupplyMargin(robot);
  const double smoothing = robot.motor.coulomb_smoothing_rad_s;
  const double gear = robot.gear_ratio;
  // Motor-side torque per wheel radian of wind-up difference.
  const double fight_gain = robot.drivetrain_stiffness_nm_rad / (gear * robot.gear_efficiency);
  for (const RunData& run : runs) {
    const auto& m = run.motor;
    const occ::motor_state_t& first = m.front();
    std::vector<Sample> seg;  // consecutive samples of the current stretch
    auto flush = [&]() {
      // Electrical samples: means over short windows (README: the speed inside a tick is
      // not the central difference; over a window the position difference is exact and
      // the drive's fast current ripple averages out).
      const int we = std::max(1, o.electrical_window_ticks);
      for (size_t k0 = 0; k0 + we <= seg.size(); k0 += we) {
        Sample mean{};
        for (int k = 0; k < we; ++k) {
          const Sample& x = seg[k0 + k];
          mean.t_s += x.t_s / we;
          mean.voltage_v += x.voltage_v / we;
          mean.current_a += x.current_a / we;
          mean.speed_rad_s += x.speed_rad_s / we;
          mean.fight_nm += x.fight_nm / we;
        }
        samples->push_back(mean);
      }
      const int w = o.window_ticks;
      for (size_t k0 = 0; k0 + w < seg.size(); k0 += w) {
        const Sample& a = seg[k0];
        const Sample& b = seg[k0 + w];
        bool ok = true;
        for (int k = 0; k <= w && ok; ++k) {
          const double v = seg[k0 + k].speed_rad_s;
          ok = std::abs(v) >= o.min_speed_rad_s && (v > 0) == (a.speed_rad_s > 0) &&
               std::isfinite(seg[k0 + k].fight_nm);
        }
        if (!ok) continue;
        // At the supply the drive no longer follows its target: the wheels wind up against
        // each other beyond what the springs' model of the fight holds (README, "Excitation
        // rules"). Counted among the otherwise usable windows.
        bool near_supply = false;
        for (int k = 0; k <= w; ++k) near_supply = near_supply || seg[k0 + k].near_supply;
        Window win{};
        // Trapezoid means over the window's samples; the mean of central differences is
        // the position difference over the window, up to half a tick at each end.
        double sum_i = 0.0, sum_s = 0.0, sum_w = 0.0, sum_f = 0.0, sum_k = 0.0;
        for (int k = 0; k <= w; ++k) {
          const double weight = (k == 0 || k == w) ? 0.5 : 1.0;  // trapezoid
          const Sample& s = seg[k0 + k];
          sum_i += weight * s.current_a;
          sum_w += weight * s.speed_rad_s;
          sum_f += weight * s.fight_nm;
          sum_s += weight * s.speed_rad_s / (std::abs(s.speed_rad_s) + smoothing);
          sum_k += weight * SmoothingLoad(robot, s.speed_rad_s, s.fight_nm);
        }
        const double span = b.t_s - a.t_s;
        win.t_s = 0.5 * (a.t_s + b.t_s);
        win.mean_current_a = sum_i / w;
        win.mean_shape = sum_s / w;
        win.mean_speed_rad_s = sum_w / w;
        win.mean_fight_nm = sum_f / w;
        win.mean_smoothing_nm = sum_k / w;
        win.accel_rad_s2 = (b.speed_rad_s - a.speed_rad_s) / span;
        if (std::abs(win.accel_rad_s2) > o.max_accel_rad_s2) continue;
        if (near_supply) {
          ++*supply_windows;
          continue;
        }
        windows->push_back(win);
      }
      seg.clear();
    };
    for (size_t k = 1; k + 1 < m.size(); ++k) {
      const bool consecutive = m[k - 1].seq + 1 == m[k].seq && m[k].seq + 1 == m[k + 1].seq;
      const double dt = (m[k + 1].utime - m[k - 1].utime) * 1e-6;
      if (!consecutive || !(dt > 0.0) || !Usable(m[k - 1], i) || !Usable(m[k], i) ||
          !Usable(m[k + 1], i)) {
        flush();
        continue;
      }
      // A wheel's encoder travel beyond the rigid body's motion is its spring's extra
      // wind-up. NaN where another drive is not usable: its spring's load is unknown then.
      std::array<double, kNumWheels> travel;
      for (int j = 0; j < kNumWheels; ++j) {
        travel[j] = Usable(m[k], j) ? robot.motor_sign[j] *
                                          (m[k].position_rad[j] - first.position_rad[j]) / gear
                                    : NAN;
      }
      const double fight =
          robot.motor_sign[i] * fight_gain * WindupBeyondBodyMotion(robot, travel, i);
      seg.push_back({m[k].utime * 1e-6, m[k].voltage_v[i], m[k].current_a[i],
                     (m[k + 1].position_rad[i] - m[k - 1].position_rad[i]) / dt, fight,
                     std::abs(m[k].voltage_v[i]) >= supply_limit_v});
    }
    flush();
  }
}

double StdDev(const std::vector<Sample>& s, double Sample::*field) {
  if (s.size() < 2) return 0.0;
  double mean = 0.0;
  for (const Sample& x : s) mean += x.*field;
  mean /= s.size();
  double var = 0.0;
  for (const Sample& x : s) var += (x.*field - mean) * (x.*field - mean);
  return std::sqrt(var / (s.size() - 1));
}

MotorFit FitOne(int i, const std::vector<Sample>& all_samples, const std::vector<Window>& windows,
                size_t supply_windows, const RobotConfig& nominal, const MotorFitOptions& o,
                std::vector<ElectricalRow>* erows, std::vector<MechanicalRow>* mrows) {
  const auto start = std::chrono::steady_clock::now();
  MotorFit fit;
  fit.motor = i;
  fit.name = kNames[i];
  const MotorParams& nm = nominal.motor;
  fit.resistance = {"resistance_ohm", nm.resistance_ohm, 0, nm.resistance_ohm, false, ""};
  fit.back_emf = {"back_emf_v_s_rad", nm.back_emf_v_s_rad, 0, nm.back_emf_v_s_rad, false, ""};
  fit.torque_constant = {
      "torque_constant_nm_a", nm.torque_constant_nm_a, 0, nm.torque_constant_nm_a, false, ""};
  fit.viscous = {"viscous_friction_nm_s_rad",
                 nm.viscous_friction_nm_s_rad,
                 0,
                 nm.viscous_friction_nm_s_rad,
                 false,
                 ""};
  // Effective values at the motor on flat ground (README): the nominal start adds the
  // rolling resistance and the robot's mass reflected through the gear.
  const double gear = nominal.gear_ratio, eta = nominal.gear_efficiency;
  const double r = nominal.geometry.wheel_radius_m;
  const double wheel_normal = nominal.magnet_force_n + nominal.mass_kg * 9.81 / kNumWheels;
  const double rolling = nominal.rolling_resistance * wheel_normal * r / (gear * eta);
  const double robot_inertia = nominal.mass_kg / kNumWheels * r * r / (gear * gear * eta);
  fit.coulomb = {"coulomb_friction_nm",
                 nm.coulomb_friction_nm + rolling,
                 0,
                 nm.coulomb_friction_nm + rolling,
                 false,
                 ""};
  fit.inertia = {"inertia_kg_m2",
                 nm.rotor_inertia_kg_m2 + robot_inertia,
                 0,
                 nm.rotor_inertia_kg_m2 + robot_inertia,
                 false,
                 ""};
  fit.inductance = {"inductance_h", nm.inductance_h, 0, nm.inductance_h, false, ""};

  // Evenly strided electrical samples beyond the cap (their information is far beyond
  // what the 2 % targets need; the cap bounds the solve time).
  std::vector<Sample> samples;
  const size_t stride = std::max<size_t>(
      1, (all_samples.size() + o.max_electrical_samples - 1) / o.max_electrical_samples);
  for (size_t k = 0; k < all_samples.size(); k += stride) samples.push_back(all_samples[k]);
  fit.electrical_samples = samples.size();
  fit.mechanical_windows = windows.size();
  fit.supply_windows = supply_windows;
  for (const Window& w : windows) {
    const double a = std::abs(w.accel_rad_s2);
    size_t& bucket = a < kSteadyAccelRadS2 ? fit.steady_ticks
                     : a < kRampAccelRadS2 ? fit.ramp_ticks
                                           : fit.step_ticks;
    bucket += o.window_ticks;
  }

  // Excitation.
  double w_min = 1e300, w_max = -1e300;
  for (const Sample& s : samples)
    w_min = std::min(w_min, s.speed_rad_s), w_max = std::max(w_max, s.speed_rad_s);
  const double speed_span = samples.empty() ? 0.0 : w_max - w_min;
  const double current_std = StdDev(samples, &Sample::current_a);
  double wabs_min = 1e300, wabs_max = 0.0;
  size_t accel_windows = 0;
  for (const Window& w : windows) {
    wabs_min = std::min(wabs_min, std::abs(w.mean_speed_rad_s));
    wabs_max = std::max(wabs_max, std::abs(w.mean_speed_rad_s));
    if (std::abs(w.accel_rad_s2) >= kMinAccelRadS2) ++accel_windows;
  }
  const double window_span = windows.empty() ? 0.0 : wabs_max - wabs_min;
  const bool fit_ke = samples.size() >= 100 && speed_span >= kMinSpeedSpanRadS;
  const bool fit_r = samples.size() >= 100 && current_std >= kMinCurrentStdA;
  const bool fit_friction =
      fit_ke && windows.size() >= kMinWindows && window_span >= kMinSpeedSpanRadS;
  // The inertia is excited by the mission's speed changes, but on the ground the fit
  // misses it by 13-43 % in simulation (calib/README.md, open issue): kept at the robot
  // file's value unless asked for.
  const bool fit_j = o.fit_inertia && fit_friction && accel_windows >= kMinAccelWindows;
  if (!fit_ke) {
    fit.back_emf.note =
        Fmt("not fitted: speed spans %.0f rad/s, needs >= %.0f rad/s (two speed levels; one "
            "speed cannot tell the back-EMF from a voltage offset)",
            speed_span, kMinSpeedSpanRadS);
  }
  if (!fit_r) {
    fit.resistance.note = Fmt("not fitted: current standard deviation %.4f A, needs >= %.3f A",
                              current_std, kMinCurrentStdA);
  }
  const double supply_margin_v = SupplyMargin(nominal);
  const std::string supply_note =
      supply_windows == 0
          ? std::string()
          : Fmt("%.0f windows at the supply limit left out (drive output within %.2f V of the ",
                double(supply_windows), supply_margin_v) +
                Fmt("%.1f V supply)", nominal.controller.supply_voltage_v);
  if (!fit_friction) {
    const std::string why =
        !fit_ke
            ? std::string("not fitted: needs k_e (torque = k_t i, k_t = k_e)")
            : Fmt("not fitted: %.0f windows above the minimum speed spanning %.0f rad/s; needs "
                  ">= 20 windows over >= 200 rad/s (one speed cannot split viscous from Coulomb)",
                  double(windows.size()), window_span) +
                  (supply_note.empty() ? "" : "; " + supply_note);
    fit.viscous.note = fit.coulomb.note = why;
  }
  if (!o.fit_inertia) {
    fit.inertia.note =
        "not fitted: on the ground the windows identify it only to 13-43 % in "
        "simulation (--fit-inertia fits it anyway); the robot file's rotor plus "
        "the robot's mass share through the gear";
  } else if (!fit_j) {
    fit.inertia.note =
        Fmt("not fitted: %.0f windows accelerating >= %.0f rad/s^2, needs >= 20 (speed steps)",
            double(accel_windows), kMinAccelRadS2);
  }
  const double tick_s = all_samples.size() > 1 ? (all_samples[1].t_s - all_samples[0].t_s) /
                                                     std::max(1, o.electrical_window_ticks)
                                               : 0.002;
  fit.inductance.note =
      Fmt("not fitted: the electrical time constant L/R = %.0f us is far below the "
          "%.1f ms tick, so the current has settled at every sample",
          nm.inductance_h / nm.resistance_ohm * 1e6, tick_s * 1e3);

  // Scaled parameters (motor_fit.h).
  double p_r = fit.resistance.value, p_ke = fit.back_emf.value * 1e3;
  double p_b = fit.viscous.value * 1e6, p_tc = fit.coulomb.value * 1e3,
         p_j = fit.inertia.value * 1e7;
  double sigma_e = WindowNoise(nominal, o.electrical_window_ticks);
  double sigma_m = WindowNoise(nominal, o.window_ticks);
  ceres::Solver::Summary summary;
  std::vector<double> e_res, m_res;
  for (int pass = 0; pass < 2; ++pass) {
    ceres::Problem problem;
    for (const Sample& s : samples) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ElectricalResidual, 1, 1, 1>(
                                   new ElectricalResidual(ElectricalOf(s, 1.0 / sigma_e))),
                               new ceres::HuberLoss(o.huber_sigmas), &p_r, &p_ke);
    }
    if (fit_friction) {
      for (const Window& w : windows) {
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<MechanicalResidual, 1, 1, 1, 1, 1>(
                                     new MechanicalResidual(MechanicalOf(w, 1.0 / sigma_m))),
                                 new ceres::HuberLoss(o.huber_sigmas), &p_ke, &p_b, &p_tc, &p_j);
      }
    }
    if (samples.empty()) break;
    // Physical bounds: positive constants within two decades of the robot file's.
    auto bound = [&](double* p, double lo, double hi) {
      if (!problem.HasParameterBlock(p)) return;
      problem.SetParameterLowerBound(p, 0, lo);
      problem.SetParameterUpperBound(p, 0, hi);
    };
    bound(&p_r, fit.resistance.nominal * 0.01, fit.resistance.nominal * 100);
    bound(&p_ke, fit.back_emf.nominal * 10, fit.back_emf.nominal * 1e5);
    bound(&p_b, 0.0, fit.viscous.nominal * 1e8);
    bound(&p_tc, 0.0, fit.coulomb.nominal * 1e5);
    bound(&p_j, fit.inertia.nominal * 1e5, fit.inertia.nominal * 1e9);
    if (!fit_r) problem.SetParameterBlockConstant(&p_r);
    if (!fit_ke) problem.SetParameterBlockConstant(&p_ke);
    if (fit_friction && !fit_j) problem.SetParameterBlockConstant(&p_j);
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = 50;
    options.function_tolerance = 1e-10;
    options.parameter_tolerance = 1e-10;
    Progress progress(std::string(kNames[i]) + " pass " + std::to_string(pass + 1), o.progress);
    options.callbacks.push_back(&progress);
    ceres::Solve(options, &problem, &summary);
    fit.iterations += static_cast<int>(summary.iterations.size());

    // Residual RMS per kind (unscaled, amperes); the second pass weights with them, so the
    // covariance below is in the data's own noise.
    e_res.clear();
    m_res.clear();
    for (const Sample& s : samples) e_res.push_back(Evaluate(ElectricalOf(s, 1.0), p_r, p_ke));
    if (fit_friction) {
      for (const Window& w : windows) {
        m_res.push_back(Evaluate(MechanicalOf(w, 1.0), p_ke, p_b, p_tc, p_j));
      }
    }
    if (!e_res.empty()) sigma_e = std::max(1e-6, Rms(e_res));
    if (!m_res.empty()) sigma_m = std::max(1e-7, Rms(m_res));
    if (pass == 1) {
      ceres::Covariance::Options co;
      co.algorithm_type = ceres::DENSE_SVD;
      co.null_space_rank = -1;
      ceres::Covariance cov(co);
      std::vector<std::pair<const double*, const double*>> blocks;
      std::vector<double*> vars;
      for (double* p : {&p_r, &p_ke, &p_b, &p_tc, &p_j}) {
        if (problem.HasParameterBlock(p) && !problem.IsParameterBlockConstant(p)) {
          blocks.push_back({p, p});
          vars.push_back(p);
        }
      }
      if (!blocks.empty() && cov.Compute(blocks, &problem)) {
        auto sd = [&](double* p, double scale) {
          if (std::find(vars.begin(), vars.end(), p) == vars.end()) return 0.0;
          double c = 0.0;
          cov.GetCovarianceBlock(p, p, &c);
          return std::sqrt(std::max(0.0, c)) * scale;
        };
        const double e_scale = std::sqrt(AutocorrelationTime(e_res));
        const double m_scale = std::sqrt(AutocorrelationTime(m_res));
        fit.resistance.sigma = sd(&p_r, 1.0) * e_scale;
        fit.back_emf.sigma = sd(&p_ke, 1e-3) * e_scale;
        fit.viscous.sigma = sd(&p_b, 1e-6) * m_scale;
        fit.coulomb.sigma = sd(&p_tc, 1e-3) * m_scale;
        fit.inertia.sigma = sd(&p_j, 1e-7) * m_scale;
      }
    }
  }
  fit.electrical_rms_a = Rms(e_res);
  fit.mechanical_rms_a = Rms(m_res);
  fit.resistance.fitted = fit_r;
  fit.back_emf.fitted = fit_ke;
  fit.viscous.fitted = fit.coulomb.fitted = fit_friction;
  fit.inertia.fitted = fit_j;
  if (fit_r) fit.resistance.value = p_r;
  if (fit_ke) fit.back_emf.value = p_ke * 1e-3;
  if (fit_friction) fit.viscous.value = p_b * 1e-6, fit.coulomb.value = p_tc * 1e-3;
  if (fit_j) fit.inertia.value = p_j * 1e-7;
  fit.torque_constant.value = fit.back_emf.value;
  fit.torque_constant.sigma = fit.back_emf.sigma;
  fit.torque_constant.fitted = fit_ke;
  fit.torque_constant.note = fit_ke
                                 ? "= k_e (SI units, power balance of the DC motor; the logs hold "
                                   "no independent torque reference)"
                                 : "not fitted: tied to k_e";
  if (fit_friction) {
    fit.coulomb.note =
        "effective at the motor: motor and gear friction plus the wheels' rolling "
        "resistance on flat ground";
    if (!supply_note.empty()) {
      fit.viscous.note = supply_note;
      fit.coulomb.note += "; " + supply_note;
    }
  }
  if (fit_j)
    fit.inertia.note = "effective at the motor: rotor plus the robot's mass share through the gear";
  fit.k_rpm_per_v = 60.0 / (2.0 * kPi * fit.back_emf.value);
  fit.k_rpm_sigma = fit.k_rpm_per_v * fit.back_emf.sigma / fit.back_emf.value;

  // Predictions for the report (at most ~4000 electrical rows per motor); the parameters
  // hold the fitted values, or the robot file's where a constant was not fitted.
  const size_t plot_stride = std::max<size_t>(1, samples.size() / 4000);
  for (size_t k = 0; k < samples.size(); k += plot_stride) {
    const Sample& s = samples[k];
    erows->push_back({s.t_s, i, s.current_a,
                      s.current_a - Evaluate(ElectricalOf(s, 1.0), p_r, p_ke), s.speed_rad_s,
                      (s.voltage_v - p_r * s.current_a) / (p_ke * 1e-3)});
  }
  for (const Window& w : windows) {
    mrows->push_back({w.t_s, i, w.mean_speed_rad_s, w.accel_rad_s2, w.mean_current_a,
                      w.mean_current_a - Evaluate(MechanicalOf(w, 1.0), p_ke, p_b, p_tc, p_j)});
  }
  fit.solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return fit;
}

}  // namespace

double WindupBeyondBodyMotion(const RobotConfig& robot,
                              const std::array<double, kNumWheels>& travel_rad, int wheel) {
  // The body's two directions in the space of the four travels: common (all ones) and
  // yaw (each wheel's lateral lever, made orthogonal to the common one). The wind-up is
  // what is left after projecting both out.
  std::array<double, kNumWheels> yaw;
  double yaw_mean = 0.0, mean = 0.0;
  for (int j = 0; j < kNumWheels; ++j) {
    yaw[j] = (IsLeft(j) ? -1.0 : 1.0) *
             (IsFront(j) ? robot.geometry.w_front_m : robot.geometry.w_rear_m);
    yaw_mean += yaw[j] / kNumWheels;
    mean += travel_rad[j] / kNumWheels;
  }
  double yaw_norm2 = 0.0, along_yaw = 0.0;
  for (int j = 0; j < kNumWheels; ++j) {
    yaw[j] -= yaw_mean;
    yaw_norm2 += yaw[j] * yaw[j];
    along_yaw += yaw[j] * travel_rad[j];
  }
  return travel_rad[wheel] - mean - yaw[wheel] * along_yaw / yaw_norm2;
}

MotorFitResult FitMotors(const std::vector<RunData>& runs, const RobotConfig& nominal,
                         const MotorFitOptions& options) {
  MotorFitResult result;
  result.motors.resize(kNumWheels);
  std::vector<ElectricalRow> erows[kNumWheels];
  std::vector<MechanicalRow> mrows[kNumWheels];
  std::vector<std::thread> threads;
  std::string errors[kNumWheels];
  for (int i = 0; i < kNumWheels; ++i) {
    threads.emplace_back([&, i]() {
      try {
        std::vector<Sample> samples;
        std::vector<Window> windows;
        size_t supply_windows = 0;
        Extract(runs, i, options, nominal, &samples, &windows, &supply_windows);
        if (samples.empty()) {
          errors[i] = std::string("motor ") + kNames[i] +
                      ": no usable ticks (drive enabled, no fault, consecutive seqs) in any log";
          return;
        }
        result.motors[i] =
            FitOne(i, samples, windows, supply_windows, nominal, options, &erows[i], &mrows[i]);
      } catch (const std::exception& e) {
        errors[i] = std::string("motor ") + kNames[i] + ": " + e.what();
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (const std::string& e : errors) {
    if (!e.empty()) throw std::runtime_error(e);
  }
  for (int i = 0; i < kNumWheels; ++i) {
    result.electrical.insert(result.electrical.end(), erows[i].begin(), erows[i].end());
    result.mechanical.insert(result.mechanical.end(), mrows[i].begin(), mrows[i].end());
  }
  return result;
}

}  // namespace occ::calib
