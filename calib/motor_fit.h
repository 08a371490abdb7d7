// Identification of the four motors from recorded ticks (calib/README.md for the models,
// the excitation rules and the identifiability of each constant).
//
//   motor_state_t ticks --> per motor: samples (V, i, w from central position differences)
//   and 50 ms windows on one side of zero speed (mean i, mean w, acceleration)
//   --> one Ceres problem per motor: electrical residuals  i - (V - k_e w) / R
//                                    mechanical residuals  i - (J a + b w + tau_c s(w)
//                                                           + known loads) / k_t
//   --> estimates with standard deviations (covariance), residual RMS, predictions
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "calib/run_data.h"
#include "calib/solver_util.h"
#include "common/robot_config.h"

namespace occ::calib {

// One identified constant. `sigma` is one standard deviation; a constant that is not
// fitted keeps the robot file's value and says why in `note`.
struct Estimate {
  std::string key;  // name in the calibration file, e.g. "resistance_ohm"
  double value = 0.0, sigma = 0.0, nominal = 0.0;
  bool fitted = false;
  std::string note;
};

struct MotorFitOptions {
  double min_speed_rad_s = 150.0;         // mechanical windows stay above this |w|
  int window_ticks = 25;                  // ticks per mechanical window (50 ms at 500 Hz)
  double max_accel_rad_s2 = 300.0;        // quasi-static windows only (README: step transients)
  int electrical_window_ticks = 10;       // electrical samples: means over this many ticks
  size_t max_electrical_samples = 40000;  // per motor; evenly strided beyond this
  double huber_sigmas = 3.0;              // robust loss: quadratic within 3 sigma
  bool fit_inertia = false;               // README: biased on the ground, off by default
  bool progress = true;                   // a progress line per solver iteration (stderr)
};

struct MotorFit {
  int motor = 0;
  std::string name;  // FL, FR, RR, RL
  Estimate resistance, back_emf, torque_constant, viscous, coulomb, inertia, inductance;
  double k_rpm_per_v = 0.0, k_rpm_sigma = 0.0;  // 60 / (2 pi k_e), the thesis' speed constant
  size_t electrical_samples = 0, mechanical_windows = 0;
  // Mechanical windows left out because the drive's output came within the supply margin
  // (calib/README.md, "Excitation rules"); not in mechanical_windows.
  size_t supply_windows = 0;
  double electrical_rms_a = 0.0, mechanical_rms_a = 0.0;  // residual RMS after the fit
  int iterations = 0;
  double solve_s = 0.0;
  // Ticks of usable data by segment kind (steady speed, ramp, step transient).
  size_t steady_ticks = 0, ramp_ticks = 0, step_ticks = 0;
  std::vector<const Estimate*> All() const {
    return {&resistance, &back_emf, &torque_constant, &viscous, &coulomb, &inertia, &inductance};
  }
};

// Measured against predicted, for the report's plots.
struct ElectricalRow {
  double t_s = 0.0;
  int motor = 0;
  double current_a = 0.0, current_pred_a = 0.0;      // predicted from V and w
  double speed_rad_s = 0.0, speed_pred_rad_s = 0.0;  // predicted from V and i
};
struct MechanicalRow {
  double t_s = 0.0;
  int motor = 0;
  double speed_rad_s = 0.0, accel_rad_s2 = 0.0;
  double current_a = 0.0, current_pred_a = 0.0;  // window mean, and from the friction model
};

struct MotorFitResult {
  std::vector<MotorFit> motors;  // FL, FR, RR, RL
  std::vector<ElectricalRow> electrical;
  std::vector<MechanicalRow> mechanical;
};

// Spring wind-up of `wheel` [rad, wheel side] from the four wheels' encoder travel since
// the start (wheel side, forward sign, order FL, FR, RR, RL): the travel beyond the rigid
// body's own motion on a flat plate, which moves the four wheels forward together and, in
// yaw, each by its lateral lever (calib/README.md, "Mechanical"). NaN if a travel is.
double WindupBeyondBodyMotion(const RobotConfig& robot,
                              const std::array<double, kNumWheels>& travel_rad, int wheel);

// Throws std::runtime_error if no run has usable ticks (enabled drives, consecutive seqs).
MotorFitResult FitMotors(const std::vector<RunData>& runs, const RobotConfig& nominal,
                         const MotorFitOptions& options);

// The constants the motor fit solves for, indices into kFittedParams.
enum FittedParam : int { kResistance, kBackEmf, kViscous, kCoulomb, kInertia, kNumFittedParams };

// One row per solved constant: where its estimate lives and its ParamSpec (key, solver
// unit, bounds). The bounds keep each within two decades of the robot file's value (the
// friction may vanish, so its lower bound is zero).
struct FittedParamSpec {
  Estimate MotorFit::*estimate;
  ParamSpec param;
};
inline constexpr FittedParamSpec kFittedParams[kNumFittedParams] = {
    {&MotorFit::resistance, {"resistance_ohm", 1.0, 0.01, 100.0, true}},          // ohm
    {&MotorFit::back_emf, {"back_emf_v_s_rad", 1e-3, 0.01, 100.0, true}},         // mV s/rad
    {&MotorFit::viscous, {"viscous_friction_nm_s_rad", 1e-6, 0.0, 100.0, true}},  // uN m s/rad
    {&MotorFit::coulomb, {"coulomb_friction_nm", 1e-3, 0.0, 100.0, true}},        // mN m
    {&MotorFit::inertia, {"inertia_kg_m2", 1e-7, 0.01, 100.0, true}},             // 1e-7 kg m^2
};
// The solver unit of parameter p in SI units.
constexpr double SiPerUnit(FittedParam p) { return kFittedParams[p].param.si_per_unit; }

// The residual functors, exposed for the Jacobian checks in the tests. Parameters are in
// kFittedParams' solver units.
struct ElectricalResidual {
  double voltage_v, current_a, speed_rad_s, inv_sigma_a;
  template <class T>
  bool operator()(const T* r_ohm, const T* ke_mv, T* residual) const {
    const T ke = ke_mv[0] * SiPerUnit(kBackEmf);
    residual[0] = (T(current_a) - (T(voltage_v) - ke * T(speed_rad_s)) / r_ohm[0]) * inv_sigma_a;
    return true;
  }
};
struct MechanicalResidual {
  double mean_current_a, mean_speed_rad_s, mean_coulomb_shape, accel_rad_s2;
  double fight_nm;  // known load from the other wheels' springs [N m]
  // Known load from the regularisations (calib/README.md, "Mechanical"): the rolling
  // resistance's own sign shape instead of the motor's, and the gear's power blend [N m].
  double smoothing_nm;
  double inv_sigma_a;
  template <class T>
  bool operator()(const T* kt_mv, const T* b_u, const T* tc_m, const T* j_7, T* residual) const {
    const T torque = j_7[0] * SiPerUnit(kInertia) * T(accel_rad_s2) +
                     b_u[0] * SiPerUnit(kViscous) * T(mean_speed_rad_s) +
                     tc_m[0] * SiPerUnit(kCoulomb) * T(mean_coulomb_shape) + T(fight_nm) +
                     T(smoothing_nm);
    residual[0] = (T(mean_current_a) - torque / (kt_mv[0] * SiPerUnit(kBackEmf))) * inv_sigma_a;
    return true;
  }
};

}  // namespace occ::calib
