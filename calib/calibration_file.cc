#include "calib/calibration_file.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

namespace occ::calib {
namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

void FeedbackYaml(const FeedbackFit& f, std::ostringstream& y) {
  y << "feedback:  # occ_feedback --calibration (src/feedback/README.md); calib/README.md\n";
  // FitFeedback has rounded them to three significant digits (feedback_fit.cc says why).
  y << "  kp_m_s_per_nm: " << Num(f.kp_m_s_per_nm) << "\n";
  y << "  ki_m_s_per_nm_s: " << Num(f.ki_m_s_per_nm_s) << "\n";
  y << "  margin_nm: " << Num(f.margin_nm) << "\n";
  y << "  model: {law: \"fight = G * mismatched travel + c\", crossover_rad_s: "
    << Num(f.crossover_rad_s) << ", crossover_rule: " << Quote(f.crossover_rule)
    << ", lag_sum_s: " << Num(f.lag_sum_s) << ", mode_rad_s: " << Num(f.mode_rad_s)
    << ", zero_rad_s: " << Num(f.zero_rad_s)
    << ", kp: \"crossover / G\", ki: \"zero * kp\", margin: \"" << Num(f.margin_sigmas)
    << " sigmas of the compared difference's noise\"}\n";
  const Estimate& g = f.stiffness;
  y << "  fit: {" << g.key << ": {value: " << Num(g.value) << ", sigma: " << Num(g.sigma)
    << ", nominal: " << Num(g.nominal) << "}, kp_sigma: " << Num(f.kp_sigma)
    << ", residual_rms_nm: " << Num(f.rms_nm) << ", noise_nm: " << Num(f.noise_nm)
    << ", noise_side_nm: [" << Num(f.noise_side_nm[0]) << ", " << Num(f.noise_side_nm[1])
    << "], noise_window_s: " << Num(f.noise_window_s) << ", samples: " << f.samples
    << ", crossings: " << f.crossings << ", note: " << Quote(f.note) << "}\n";
}

}  // namespace

std::string CalibrationYaml(const CalibrationInputs& in, const RobotConfig& nominal,
                            const MotorFitResult* motors_fit, const FeedbackFit* feedback) {
  std::ostringstream y;
  y << "# Calibration written by ./occ calibrate (calib/README.md). The drivetrain manager reads\n"
       "# `motors:` (--calibration FILE), the feedback node `feedback:`; `fit:` holds every\n"
       "# estimate with its standard deviation, and why a constant was not fitted.\n";
  y << "source:\n  robot: " << Quote(in.robot_file) << "\n  logs:\n";
  for (const std::string& l : in.logs) y << "    - " << Quote(l) << "\n";
  if (!in.damaged.empty()) {
    y << "  damaged:\n";
    for (const std::string& d : in.damaged) y << "    - " << Quote(d) << "\n";
  }
  if (feedback != nullptr && feedback->fitted) {
    FeedbackYaml(*feedback, y);
  } else if (feedback != nullptr) {
    y << "# feedback: " << feedback->note << "\n";
  }
  if (motors_fit == nullptr) {
    y << "# motors: not fitted (no run without obstacles)\n";
    return y.str();
  }
  const MotorFitResult& motors = *motors_fit;
  y << "motors:\n";
  for (const MotorFit& m : motors.motors) {
    y << "  - name: " << m.name << "\n";
    y << "    sign: " << (nominal.motor_sign[m.motor] > 0 ? 1 : -1) << "\n";
    y << "    torque_constant_nm_a: " << Num(m.torque_constant.value) << "\n";
    y << "    gear_efficiency: " << Num(nominal.gear_efficiency)
      << "  # robot file: flat-ground runs cannot separate it from k_t\n";
  }
  y << "fit:\n";
  for (const MotorFit& m : motors.motors) {
    y << "  " << m.name << ":\n";
    for (const Estimate* e : m.All()) {
      y << "    " << e->key << ": {value: " << Num(e->value) << ", sigma: " << Num(e->sigma)
        << ", nominal: " << Num(e->nominal) << ", fitted: " << (e->fitted ? "true" : "false");
      if (!e->note.empty()) y << ", note: " << Quote(e->note);
      y << "}\n";
    }
    y << "    k_rpm_per_v: {value: " << Num(m.k_rpm_per_v) << ", sigma: " << Num(m.k_rpm_sigma)
      << "}\n";
    y << "    residual_rms_a: {electrical: " << Num(m.electrical_rms_a)
      << ", mechanical: " << Num(m.mechanical_rms_a) << "}\n";
    y << "    data: {electrical_samples: " << m.electrical_samples
      << ", mechanical_windows: " << m.mechanical_windows
      << ", supply_limited_windows: " << m.supply_windows << ", steady_ticks: " << m.steady_ticks
      << ", ramp_ticks: " << m.ramp_ticks << ", step_ticks: " << m.step_ticks << "}\n";
  }
  return y.str();
}

std::string ReportMarkdown(const CalibrationInputs& in, const MotorFitResult* motors_fit,
                           const FeedbackFit* feedback) {
  std::ostringstream r;
  r << "# Calibration report\n\nRobot file: `" << in.robot_file << "`. Logs:\n\n";
  for (const std::string& l : in.logs) r << "- `" << l << "`\n";
  for (const std::string& d : in.damaged) r << "- damaged, used up to the damage: " << d << "\n";
  if (feedback != nullptr) {
    r << "\n## Feedback gain\n\nModel (calib/README.md): per side, the fight torque "
         "`tau_follower - rho tau_leader = G x + c`, x the follower's commanded travel beyond "
         "the announced profile's. ";
    if (feedback->fitted) {
      const Estimate& g = feedback->stiffness;
      r << "G = " << Num(g.value) << " ± " << Num(g.sigma) << " N m per m (robot file k/r "
        << Num(g.nominal) << "), residual RMS " << Num(feedback->rms_nm)
        << " N m; noise of the compared torque difference (compensated, filtered, its part "
           "faster than the loop) "
        << Num(feedback->noise_side_nm[0]) << " / " << Num(feedback->noise_side_nm[1])
        << " N m left / right; " << feedback->note << ".\n\n"
        << "Gains: kp = " << Num(feedback->crossover_rad_s)
        << " rad/s / G = " << Num(feedback->kp_m_s_per_nm) << " ± " << Num(feedback->kp_sigma)
        << " m/s per N m, ki = " << Num(feedback->zero_rad_s)
        << " rad/s · kp = " << Num(feedback->ki_m_s_per_nm_s)
        << " m/s per N m s, margin = " << Num(feedback->margin_sigmas)
        << " sigmas of the noisier side = " << Num(feedback->margin_nm)
        << " N m.\n\n![fight](calibration_fight.png)\n";
    } else {
      r << "\n\n" << feedback->note << "\n";
    }
  }
  if (motors_fit == nullptr) {
    r << "\nMotors: not fitted (every log is an obstacle run).\n";
    return r.str();
  }
  const MotorFitResult& motors = *motors_fit;
  r << "\nModels (calib/README.md): electrical `V = R i + k_e w` per tick; mechanical "
       "`k_t i = J a + b w + tau_c w/(|w|+w_s)` per 50 ms window on one side of zero speed. "
       "Values ± one standard deviation (covariance of the robust fit, weighted by each "
       "residual kind's RMS).\n\n";
  for (const MotorFit& m : motors.motors) {
    r << "## Motor " << m.name << "\n\n| constant | value | ± sigma | robot file | note |\n"
      << "|---|---|---|---|---|\n";
    for (const Estimate* e : m.All()) {
      r << "| " << e->key << " | " << (e->fitted ? Num(e->value) : "—") << " | "
        << (e->fitted ? Num(e->sigma) : "—") << " | " << Num(e->nominal) << " | " << e->note
        << " |\n";
    }
    r << "| k_rpm (rpm/V) | " << Num(m.k_rpm_per_v) << " | " << Num(m.k_rpm_sigma)
      << " | | 60/(2π k_e) |\n\n";
    r << "Data: " << m.electrical_samples << " electrical samples, " << m.mechanical_windows
      << " mechanical windows (" << m.steady_ticks << " steady, " << m.ramp_ticks << " ramp, "
      << m.step_ticks << " step ticks; " << m.supply_windows
      << " windows at the supply limit left out). Residual RMS: " << Num(m.electrical_rms_a * 1e3)
      << " mA electrical, " << Num(m.mechanical_rms_a * 1e3) << " mA mechanical; " << m.iterations
      << " solver iterations, " << Num(m.solve_s) << " s.\n\n";
  }
  r << "## Measured against predicted\n\n"
       "![current](calibration_current.png)\n\n![speed](calibration_speed.png)\n\n"
       "![friction](calibration_friction.png)\n\n"
       "Series: `calibration_electrical.csv`, `calibration_mechanical.csv`.\n";
  return r.str();
}

std::string ElectricalCsv(const MotorFitResult& motors) {
  std::ostringstream c;
  c << "t_s,motor,current_a,current_pred_a,speed_rad_s,speed_pred_rad_s\n";
  for (const ElectricalRow& e : motors.electrical) {
    c << Num(e.t_s) << "," << e.motor << "," << Num(e.current_a) << "," << Num(e.current_pred_a)
      << "," << Num(e.speed_rad_s) << "," << Num(e.speed_pred_rad_s) << "\n";
  }
  return c.str();
}

std::string MechanicalCsv(const MotorFitResult& motors) {
  std::ostringstream c;
  c << "t_s,motor,speed_rad_s,accel_rad_s2,current_a,current_pred_a\n";
  for (const MechanicalRow& m : motors.mechanical) {
    c << Num(m.t_s) << "," << m.motor << "," << Num(m.speed_rad_s) << "," << Num(m.accel_rad_s2)
      << "," << Num(m.current_a) << "," << Num(m.current_pred_a) << "\n";
  }
  return c.str();
}

std::string FightCsv(const FeedbackFit& feedback) {
  std::ostringstream c;
  c << "t_s,side,travel_m,torque_nm,torque_pred_nm\n";
  for (const FightRow& f : feedback.rows) {
    c << Num(f.t_s) << "," << f.side << "," << Num(f.travel_m) << "," << Num(f.torque_nm) << ","
      << Num(f.predicted_nm) << "\n";
  }
  return c.str();
}

}  // namespace occ::calib
