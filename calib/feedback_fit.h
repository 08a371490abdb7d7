// The front/rear fight identified from obstacle runs, and the feedback gain and margin
// derived from it (calib/README.md, "Feedback gain", states the model and the derivation).
//
//   obstacle run: wheel state (torques, speeds), motor commands, announcements
//   --> per side (left FL/RL, right FR/RR): the commanded wheel travel through an offline
//       feedforward table of the announced profile (the one the feedforward node builds):
//       x = the follower's commanded travel beyond what the geometry allows for the
//       leader's [m], and the fight torque y = tau_follower - rho tau_leader [N m]
//       (rho = the profile's follower/leader speed ratio; rotor acceleration removed)
//   --> one Ceres problem: y = G x + c (c per crossing and side), Huber loss
//   --> G [N m per m] with its standard deviation; kp = omega_c / G, ki = z kp; the
//       margin from the noise of what the controller compares: the rotor-compensated,
//       low-passed front - rear torque difference, its part faster than the loop
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "calib/motor_fit.h"
#include "calib/run_data.h"
#include "calib/solver_util.h"
#include "common/robot_config.h"

namespace occ::calib {

struct FeedbackFitOptions {
  // Design of the loop (README): crossover omega_c = G kp at the lower of 1 / (lag_ratio
  // T_sum), T_sum the loop's small lags (the torque filter, two ticks, the drive's speed
  // loop and its speed filter, from the robot file), and mode_ratio times the drivetrain
  // mode sqrt(G r / (J_m N^2)); crossover_rad_s > 0 sets omega_c instead. PI zero z = ki / kp.
  double lag_ratio = 3.0;
  double mode_ratio = 0.5;
  double crossover_rad_s = 0.0;
  double zero_rad_s = 40.0;
  double filter_hz = 20.0;     // the feedback's torque low-pass (config/feedback.yaml)
  double margin_sigmas = 3.0;  // deadband = this many sigmas of the compared difference's noise
  double min_travel_span_m = 2e-4;  // excitation: x must span at least this
  double huber_sigmas = 3.0;
  bool progress = true;
};

// One tick of one side, for the report's plot (measured fight torque against G x + c).
struct FightRow {
  double t_s = 0.0;
  int side = 0;  // 0 left, 1 right
  double travel_m = 0.0, torque_nm = 0.0, predicted_nm = 0.0;
};

struct FeedbackFit {
  bool fitted = false;
  std::string note;    // why not fitted, or what the data were
  Estimate stiffness;  // G, key "fight_stiffness_nm_per_m"
  // kp, ki and the margin rounded to three significant digits (feedback_fit.cc says why);
  // ki = z times the rounded kp, rounded.
  double kp_m_s_per_nm = 0.0, kp_sigma = 0.0, ki_m_s_per_nm_s = 0.0, margin_nm = 0.0;
  double margin_sigmas = 0.0;
  double crossover_rad_s = 0.0, zero_rad_s = 0.0;
  // The small lags behind omega_c [s]: torque filter, two ticks, drive speed loop, its filter.
  double lag_filter_s = 0.0, lag_ticks_s = 0.0, lag_drive_s = 0.0, lag_speed_filter_s = 0.0;
  double lag_sum_s = 0.0;
  double mode_rad_s = 0.0;     // the drivetrain mode: rotor inertia on the fitted stiffness
  std::string crossover_rule;  // which bound set omega_c
  double rms_nm = 0.0;         // residual RMS of the fit
  // Noise of the compared difference (filtered, compensated front - rear, per side): robust
  // sigma of its part faster than the loop (about its centred mean over noise_window_s =
  // 2/omega_c); noise_nm is the noisier side's, the margin margin_sigmas times it.
  double noise_side_nm[2] = {0.0, 0.0};
  double noise_window_s = 0.0;
  double noise_nm = 0.0;
  double travel_span_m = 0.0;  // excitation: span of x
  size_t samples = 0, crossings = 0, obstacle_runs = 0;
  int iterations = 0;
  std::vector<FightRow> rows;
};

// Uses the runs that hold obstacle announcements, wheel states and motor commands; the
// others are ignored. Never throws on missing data: `fitted` false and `note` say why.
FeedbackFit FitFeedback(const std::vector<RunData>& runs, const RobotConfig& robot,
                        const FeedbackFitOptions& options);

// The fight stiffness G's row: solved in kN m per m, bounded to 1 .. 1e6 N m per m (SI
// values, not multiples of the robot file's k/r).
inline constexpr ParamSpec kStiffnessParam = {"fight_stiffness_nm_per_m", 1e3, 1.0, 1e6, false};

// The residual functor, exposed for the Jacobian check. G in kN m per m (order 1).
struct FightResidual {
  double travel_m, torque_nm, inv_sigma_nm;
  template <class T>
  bool operator()(const T* g_knm_per_m, const T* offset_nm, T* residual) const {
    residual[0] =
        (T(torque_nm) - g_knm_per_m[0] * kStiffnessParam.si_per_unit * T(travel_m) - offset_nm[0]) *
        T(inv_sigma_nm);
    return true;
  }
};

}  // namespace occ::calib
