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

// A wheel's rolling resistance reflected to its motor on flat ground [N m]: mu_r times
// the wheel's normal force (magnet plus a quarter of the weight) at the rim, through the
// gear (driving: over eta).
double RollingAtMotorNm(const RobotConfig& robot) {
  const double normal = robot.magnet_force_n + robot.mass_kg * kGravity_m_s2 / kNumWheels;
  return robot.rolling_resistance * normal * robot.geometry.wheel_radius_m /
         (robot.gear_ratio * robot.gear_efficiency);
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
  const double rolling_nm = RollingAtMotorNm(robot);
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

// The one usable-motor rule (motor_status::Usable) and finite data. kNotReady and
// kBusError need no test of their own: a drive that is not ready is not in Operation
// Enabled, and a bus error that loses data sets kNoData.
bool Usable(const occ::motor_state_t& m, int i) {
  return motor_status::Usable(m.status[i]) && std::isfinite(m.position_rad[i]) &&
         std::isfinite(m.current_a[i]) && std::isfinite(m.voltage_v[i]);
}

// Electrical samples of one stretch: means over short windows (README: the speed inside a
// tick is not the central difference; over a window the position difference is exact and
// the drive's fast current ripple averages out).
void ElectricalMeans(const std::vector<Sample>& seg, const MotorFitOptions& o,
                     std::vector<Sample>* samples) {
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
}

// The mechanical window of seg[k0 .. k0 + w]: trapezoid means over its samples (the mean
// of central differences is the position difference over the window, up to half a tick
// at each end) and its acceleration.
Window WindowAt(const std::vector<Sample>& seg, size_t k0, int w, const RobotConfig& robot) {
  const double smoothing = robot.motor.coulomb_smoothing_rad_s;
  const Sample& a = seg[k0];
  const Sample& b = seg[k0 + w];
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
  Window win{};
  win.t_s = 0.5 * (a.t_s + b.t_s);
  win.mean_current_a = sum_i / w;
  win.mean_shape = sum_s / w;
  win.mean_speed_rad_s = sum_w / w;
  win.mean_fight_nm = sum_f / w;
  win.mean_smoothing_nm = sum_k / w;
  win.accel_rad_s2 = (b.speed_rad_s - a.speed_rad_s) / span;
  return win;
}

// Mechanical windows of one stretch: W + 1 consecutive samples on one side of zero, above
// the minimum speed, with a known fight.
void MechanicalWindows(const std::vector<Sample>& seg, const MotorFitOptions& o,
                       const RobotConfig& robot, std::vector<Window>* windows,
                       size_t* supply_windows) {
  const int w = o.window_ticks;
  for (size_t k0 = 0; k0 + w < seg.size(); k0 += w) {
    const Sample& a = seg[k0];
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
    const Window win = WindowAt(seg, k0, w, robot);
    if (std::abs(win.accel_rad_s2) > o.max_accel_rad_s2) continue;
    if (near_supply) {
      ++*supply_windows;
      continue;
    }
    windows->push_back(win);
  }
}

// Motor i's sample at tick k of a run (k - 1 and k + 1 usable, consecutive): central
// difference speed, and the fight, from the wheels' encoder travel since `first` beyond
// the rigid body's motion (its spring's extra wind-up; NaN where another drive is not
// usable: its spring's load is unknown then).
Sample SampleAt(const std::vector<occ::motor_state_t>& m, size_t k, int i, const RobotConfig& robot,
                double supply_limit_v) {
  const double gear = robot.gear_ratio;
  // Motor-side torque per wheel radian of wind-up difference.
  const double fight_gain = robot.drivetrain_stiffness_nm_rad / (gear * robot.gear_efficiency);
  const occ::motor_state_t& first = m.front();
  const double dt = (m[k + 1].utime - m[k - 1].utime) * 1e-6;
  std::array<double, kNumWheels> travel;
  for (int j = 0; j < kNumWheels; ++j) {
    travel[j] = Usable(m[k], j)
                    ? robot.motor_sign[j] * (m[k].position_rad[j] - first.position_rad[j]) / gear
                    : NAN;
  }
  const double fight = robot.motor_sign[i] * fight_gain * WindupBeyondBodyMotion(robot, travel, i);
  return {m[k].utime * 1e-6,
          m[k].voltage_v[i],
          m[k].current_a[i],
          (m[k + 1].position_rad[i] - m[k - 1].position_rad[i]) / dt,
          fight,
          std::abs(m[k].voltage_v[i]) >= supply_limit_v};
}

// Samples and windows of motor i over every run, stretch by stretch of consecutive usable
// ticks (a sample needs its neighbours: central difference).
void Extract(const std::vector<RunData>& runs, int i, const MotorFitOptions& o,
             const RobotConfig& robot, std::vector<Sample>* samples, std::vector<Window>* windows,
             size_t* supply_windows) {
  const double supply_limit_v = robot.controller.supply_voltage_v - SupplyMargin(robot);
  for (const RunData& run : runs) {
    const auto& m = run.motor;
    std::vector<Sample> seg;  // consecutive samples of the current stretch
    auto flush = [&]() {
      ElectricalMeans(seg, o, samples);
      MechanicalWindows(seg, o, robot, windows, supply_windows);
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
      seg.push_back(SampleAt(m, k, i, robot, supply_limit_v));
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

// The solver's parameters, in kFittedParams' units, indexed by FittedParam.
using SolverParams = std::array<double, kNumFittedParams>;

// Which constants the data identify (calib/README.md, "Excitation rules").
struct Identifiable {
  bool r = false, ke = false, friction = false, inertia = false;
  std::string supply_note;  // the windows left out at the supply limit; empty if none
};

// Step 1, seed: every constant at the robot file's value, where the solver starts and
// what a constant that is not fitted keeps. Effective values at the motor on flat ground
// (README): the Coulomb friction adds the rolling resistance, the inertia the robot's
// mass reflected through the gear.
MotorFit Seed(int i, const RobotConfig& nominal) {
  MotorFit fit;
  fit.motor = i;
  fit.name = kNames[i];
  const MotorParams& nm = nominal.motor;
  const double gear = nominal.gear_ratio, eta = nominal.gear_efficiency;
  const double r = nominal.geometry.wheel_radius_m;
  const double robot_inertia = nominal.mass_kg / kNumWheels * r * r / (gear * gear * eta);
  SolverParams seed{};
  seed[kResistance] = nm.resistance_ohm;
  seed[kBackEmf] = nm.back_emf_v_s_rad;
  seed[kViscous] = nm.viscous_friction_nm_s_rad;
  seed[kCoulomb] = nm.coulomb_friction_nm + RollingAtMotorNm(nominal);
  seed[kInertia] = nm.rotor_inertia_kg_m2 + robot_inertia;
  for (int p = 0; p < kNumFittedParams; ++p) {
    fit.*kFittedParams[p].estimate = {kFittedParams[p].param.key, seed[p], 0, seed[p], false, ""};
  }
  fit.torque_constant = {
      "torque_constant_nm_a", nm.torque_constant_nm_a, 0, nm.torque_constant_nm_a, false, ""};
  fit.inductance = {"inductance_h", nm.inductance_h, 0, nm.inductance_h, false, ""};
  return fit;
}

// Step 2, select the data: evenly strided electrical samples beyond the cap (their
// information is far beyond what the 2 % targets need; the cap bounds the solve time),
// and the counts the report gives.
std::vector<Sample> SelectData(const std::vector<Sample>& all_samples,
                               const std::vector<Window>& windows, size_t supply_windows,
                               const MotorFitOptions& o, MotorFit* fit) {
  std::vector<Sample> samples;
  const size_t stride = std::max<size_t>(
      1, (all_samples.size() + o.max_electrical_samples - 1) / o.max_electrical_samples);
  for (size_t k = 0; k < all_samples.size(); k += stride) samples.push_back(all_samples[k]);
  fit->electrical_samples = samples.size();
  fit->mechanical_windows = windows.size();
  fit->supply_windows = supply_windows;
  for (const Window& w : windows) {
    const double a = std::abs(w.accel_rad_s2);
    size_t& bucket = a < kSteadyAccelRadS2 ? fit->steady_ticks
                     : a < kRampAccelRadS2 ? fit->ramp_ticks
                                           : fit->step_ticks;
    bucket += o.window_ticks;
  }
  return samples;
}

// What the data excite: the speed span and the current's spread of the electrical
// samples, the mechanical windows' span of |speed| and how many accelerate.
struct Excitation {
  double speed_span = 0.0, current_std = 0.0, window_span = 0.0;
  size_t accel_windows = 0;
};
Excitation MeasureExcitation(const std::vector<Sample>& samples,
                             const std::vector<Window>& windows) {
  Excitation x;
  double w_min = 1e300, w_max = -1e300;
  for (const Sample& s : samples)
    w_min = std::min(w_min, s.speed_rad_s), w_max = std::max(w_max, s.speed_rad_s);
  x.speed_span = samples.empty() ? 0.0 : w_max - w_min;
  x.current_std = StdDev(samples, &Sample::current_a);
  double wabs_min = 1e300, wabs_max = 0.0;
  for (const Window& w : windows) {
    wabs_min = std::min(wabs_min, std::abs(w.mean_speed_rad_s));
    wabs_max = std::max(wabs_max, std::abs(w.mean_speed_rad_s));
    if (std::abs(w.accel_rad_s2) >= kMinAccelRadS2) ++x.accel_windows;
  }
  x.window_span = windows.empty() ? 0.0 : wabs_max - wabs_min;
  return x;
}

// Step 3, check identifiability: which constants the excitation identifies.
Identifiable CheckIdentifiability(const Excitation& x, size_t samples, size_t windows,
                                  size_t supply_windows, const RobotConfig& nominal,
                                  const MotorFitOptions& o) {
  Identifiable id;
  id.ke = samples >= 100 && x.speed_span >= kMinSpeedSpanRadS;
  id.r = samples >= 100 && x.current_std >= kMinCurrentStdA;
  id.friction = id.ke && windows >= kMinWindows && x.window_span >= kMinSpeedSpanRadS;
  // The inertia is excited by the mission's speed changes, but on the ground the fit
  // misses it by 13-43 % in simulation (calib/README.md, open issue): kept at the robot
  // file's value unless asked for.
  id.inertia = o.fit_inertia && id.friction && x.accel_windows >= kMinAccelWindows;
  if (supply_windows != 0) {
    id.supply_note =
        Fmt("%.0f windows at the supply limit left out (drive output within %.2f V of the ",
            double(supply_windows), SupplyMargin(nominal)) +
        Fmt("%.1f V supply)", nominal.controller.supply_voltage_v);
  }
  return id;
}

// Step 3's notes: why each constant that the data do not identify keeps the robot file's
// value (tick_s: the log's tick, for the inductance).
void NoteUnfitted(const Excitation& x, size_t windows, const Identifiable& id,
                  const RobotConfig& nominal, const MotorFitOptions& o, double tick_s,
                  MotorFit* fit) {
  if (!id.ke) {
    fit->back_emf.note =
        Fmt("not fitted: speed spans %.0f rad/s, needs >= %.0f rad/s (two speed levels; one "
            "speed cannot tell the back-EMF from a voltage offset)",
            x.speed_span, kMinSpeedSpanRadS);
  }
  if (!id.r) {
    fit->resistance.note = Fmt("not fitted: current standard deviation %.4f A, needs >= %.3f A",
                               x.current_std, kMinCurrentStdA);
  }
  if (!id.friction) {
    const std::string why =
        !id.ke
            ? std::string("not fitted: needs k_e (torque = k_t i, k_t = k_e)")
            : Fmt("not fitted: %.0f windows above the minimum speed spanning %.0f rad/s; needs "
                  ">= 20 windows over >= 200 rad/s (one speed cannot split viscous from Coulomb)",
                  double(windows), x.window_span) +
                  (id.supply_note.empty() ? "" : "; " + id.supply_note);
    fit->viscous.note = fit->coulomb.note = why;
  }
  if (!o.fit_inertia) {
    fit->inertia.note =
        "not fitted: on the ground the windows identify it only to 13-43 % in "
        "simulation (--fit-inertia fits it anyway); the robot file's rotor plus "
        "the robot's mass share through the gear";
  } else if (!id.inertia) {
    fit->inertia.note =
        Fmt("not fitted: %.0f windows accelerating >= %.0f rad/s^2, needs >= 20 (speed steps)",
            double(x.accel_windows), kMinAccelRadS2);
  }
  const MotorParams& nm = nominal.motor;
  fit->inductance.note =
      Fmt("not fitted: the electrical time constant L/R = %.0f us is far below the "
          "%.1f ms tick, so the current has settled at every sample",
          nm.inductance_h / nm.resistance_ohm * 1e6, tick_s * 1e3);
}

// Step 4, build the problem: Huber-robust electrical residuals (R, k_e) and, where the
// friction is identified, mechanical ones (k_e, b, tau_c, J); each parameter bounded by
// its kFittedParams row, the ones not identified held at their start.
void BuildProblem(const std::vector<Sample>& samples, const std::vector<Window>& windows,
                  const Identifiable& id, const MotorFit& fit, double sigma_e, double sigma_m,
                  const MotorFitOptions& o, SolverParams* p, ceres::Problem* problem) {
  double* q = p->data();
  for (const Sample& s : samples) {
    problem->AddResidualBlock(new ceres::AutoDiffCostFunction<ElectricalResidual, 1, 1, 1>(
                                  new ElectricalResidual(ElectricalOf(s, 1.0 / sigma_e))),
                              new ceres::HuberLoss(o.huber_sigmas), &q[kResistance], &q[kBackEmf]);
  }
  if (id.friction) {
    for (const Window& w : windows) {
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<MechanicalResidual, 1, 1, 1, 1, 1>(
                                    new MechanicalResidual(MechanicalOf(w, 1.0 / sigma_m))),
                                new ceres::HuberLoss(o.huber_sigmas), &q[kBackEmf], &q[kViscous],
                                &q[kCoulomb], &q[kInertia]);
    }
  }
  for (int k = 0; k < kNumFittedParams; ++k) {
    SetBounds(problem, &q[k], kFittedParams[k].param, (fit.*kFittedParams[k].estimate).nominal);
  }
  if (!id.r) problem->SetParameterBlockConstant(&q[kResistance]);
  if (!id.ke) problem->SetParameterBlockConstant(&q[kBackEmf]);
  if (id.friction && !id.inertia) problem->SetParameterBlockConstant(&q[kInertia]);
}

// Step 5, solve; returns the iterations taken.
int Solve(const std::string& label, bool progress_lines, ceres::Problem* problem) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 50;
  options.function_tolerance = 1e-10;
  options.parameter_tolerance = 1e-10;
  Progress progress(label, progress_lines);
  options.callbacks.push_back(&progress);
  ceres::Solver::Summary summary;
  ceres::Solve(options, problem, &summary);
  return static_cast<int>(summary.iterations.size());
}

// Step 6, residuals per kind (unscaled, amperes) at the solution.
void Residuals(const std::vector<Sample>& samples, const std::vector<Window>& windows,
               bool friction, const SolverParams& p, std::vector<double>* e_res,
               std::vector<double>* m_res) {
  e_res->clear();
  m_res->clear();
  for (const Sample& s : samples) {
    e_res->push_back(Evaluate(ElectricalOf(s, 1.0), p[kResistance], p[kBackEmf]));
  }
  if (!friction) return;
  for (const Window& w : windows) {
    m_res->push_back(
        Evaluate(MechanicalOf(w, 1.0), p[kBackEmf], p[kViscous], p[kCoulomb], p[kInertia]));
  }
}

// Step 7, read the covariance: each free parameter's standard deviation in SI units,
// scaled by the square root of its residuals' autocorrelation time (the electrical ones
// for R and k_e, the mechanical ones for the friction and the inertia).
void ReadCovariance(ceres::Problem* problem, const std::vector<double>& e_res,
                    const std::vector<double>& m_res, SolverParams* p, MotorFit* fit) {
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks;
  bool free[kNumFittedParams] = {};
  for (int k = 0; k < kNumFittedParams; ++k) {
    double* q = &(*p)[k];
    free[k] = problem->HasParameterBlock(q) && !problem->IsParameterBlockConstant(q);
    if (free[k]) blocks.push_back({q, q});
  }
  if (blocks.empty() || !cov.Compute(blocks, problem)) return;
  const double e_scale = std::sqrt(AutocorrelationTime(e_res));
  const double m_scale = std::sqrt(AutocorrelationTime(m_res));
  for (int k = 0; k < kNumFittedParams; ++k) {
    double c = 0.0;
    if (free[k]) cov.GetCovarianceBlock(&(*p)[k], &(*p)[k], &c);
    const double sd = free[k] ? std::sqrt(std::max(0.0, c)) * SiPerUnit(FittedParam(k)) : 0.0;
    const bool electrical = k == kResistance || k == kBackEmf;
    (fit->*kFittedParams[k].estimate).sigma = sd * (electrical ? e_scale : m_scale);
  }
}

// Steps 4 to 7 twice: the second pass weights the residuals with the first's RMS, so the
// covariance is in the data's own noise.
void SolveTwoPasses(const std::vector<Sample>& samples, const std::vector<Window>& windows,
                    const Identifiable& id, const RobotConfig& nominal, const MotorFitOptions& o,
                    SolverParams* p, MotorFit* fit) {
  double sigma_e = WindowNoise(nominal, o.electrical_window_ticks);
  double sigma_m = WindowNoise(nominal, o.window_ticks);
  std::vector<double> e_res, m_res;
  for (int pass = 0; pass < 2 && !samples.empty(); ++pass) {
    ceres::Problem problem;
    BuildProblem(samples, windows, id, *fit, sigma_e, sigma_m, o, p, &problem);
    fit->iterations += Solve(fit->name + " pass " + std::to_string(pass + 1), o.progress, &problem);
    Residuals(samples, windows, id.friction, *p, &e_res, &m_res);
    if (!e_res.empty()) sigma_e = std::max(1e-6, Rms(e_res));
    if (!m_res.empty()) sigma_m = std::max(1e-7, Rms(m_res));
    if (pass == 1) ReadCovariance(&problem, e_res, m_res, p, fit);
  }
  fit->electrical_rms_a = Rms(e_res);
  fit->mechanical_rms_a = Rms(m_res);
}

// Step 8, write the result: the identified constants take the solution (in SI units),
// k_t = k_e, and the notes on what each value is.
void WriteResult(const Identifiable& id, const SolverParams& p, MotorFit* fit) {
  const bool fitted[kNumFittedParams] = {id.r, id.ke, id.friction, id.friction, id.inertia};
  for (int k = 0; k < kNumFittedParams; ++k) {
    Estimate& e = fit->*kFittedParams[k].estimate;
    e.fitted = fitted[k];
    if (fitted[k]) e.value = kFittedParams[k].param.ToSi(p[k]);
  }
  fit->torque_constant.value = fit->back_emf.value;
  fit->torque_constant.sigma = fit->back_emf.sigma;
  fit->torque_constant.fitted = id.ke;
  fit->torque_constant.note = id.ke ? "= k_e (SI units, power balance of the DC motor; the logs "
                                      "hold no independent torque reference)"
                                    : "not fitted: tied to k_e";
  if (id.friction) {
    fit->coulomb.note =
        "effective at the motor: motor and gear friction plus the wheels' rolling "
        "resistance on flat ground";
    if (!id.supply_note.empty()) {
      fit->viscous.note = id.supply_note;
      fit->coulomb.note += "; " + id.supply_note;
    }
  }
  if (id.inertia) {
    fit->inertia.note =
        "effective at the motor: rotor plus the robot's mass share through the gear";
  }
  fit->k_rpm_per_v = 60.0 / (2.0 * kPi * fit->back_emf.value);
  fit->k_rpm_sigma = fit->k_rpm_per_v * fit->back_emf.sigma / fit->back_emf.value;
}

// Step 9, predictions for the report (at most ~4000 electrical rows per motor); the
// parameters hold the fitted values, or the robot file's where a constant was not fitted.
void Predict(int i, const std::vector<Sample>& samples, const std::vector<Window>& windows,
             const SolverParams& p, std::vector<ElectricalRow>* erows,
             std::vector<MechanicalRow>* mrows) {
  const size_t plot_stride = std::max<size_t>(1, samples.size() / 4000);
  for (size_t k = 0; k < samples.size(); k += plot_stride) {
    const Sample& s = samples[k];
    erows->push_back({s.t_s, i, s.current_a,
                      s.current_a - Evaluate(ElectricalOf(s, 1.0), p[kResistance], p[kBackEmf]),
                      s.speed_rad_s,
                      (s.voltage_v - p[kResistance] * s.current_a) /
                          kFittedParams[kBackEmf].param.ToSi(p[kBackEmf])});
  }
  for (const Window& w : windows) {
    mrows->push_back({w.t_s, i, w.mean_speed_rad_s, w.accel_rad_s2, w.mean_current_a,
                      w.mean_current_a - Evaluate(MechanicalOf(w, 1.0), p[kBackEmf], p[kViscous],
                                                  p[kCoulomb], p[kInertia])});
  }
}

MotorFit FitOne(int i, const std::vector<Sample>& all_samples, const std::vector<Window>& windows,
                size_t supply_windows, const RobotConfig& nominal, const MotorFitOptions& o,
                std::vector<ElectricalRow>* erows, std::vector<MechanicalRow>* mrows) {
  const auto start = std::chrono::steady_clock::now();
  MotorFit fit = Seed(i, nominal);
  const std::vector<Sample> samples = SelectData(all_samples, windows, supply_windows, o, &fit);
  const Excitation x = MeasureExcitation(samples, windows);
  const Identifiable id =
      CheckIdentifiability(x, samples.size(), windows.size(), supply_windows, nominal, o);
  const double tick_s = all_samples.size() > 1 ? (all_samples[1].t_s - all_samples[0].t_s) /
                                                     std::max(1, o.electrical_window_ticks)
                                               : 0.002;
  NoteUnfitted(x, windows.size(), id, nominal, o, tick_s, &fit);
  SolverParams p;
  for (int k = 0; k < kNumFittedParams; ++k) {
    p[k] = kFittedParams[k].param.ToSolver((fit.*kFittedParams[k].estimate).value);
  }
  SolveTwoPasses(samples, windows, id, nominal, o, &p, &fit);
  WriteResult(id, p, &fit);
  Predict(i, samples, windows, p, erows, mrows);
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
