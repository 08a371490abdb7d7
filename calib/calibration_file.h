// The calibration tool's outputs: the calibration YAML that the drivetrain manager and
// the feedback node load (--calibration FILE), the markdown report and the CSV series
// behind its plots (calib/README.md lists its sections; docs/results/calib.md shows one).
#pragma once

#include <string>
#include <vector>

#include "calib/feedback_fit.h"
#include "calib/motor_fit.h"
#include "calib/run_data.h"
#include "common/robot_config.h"

namespace occ::calib {

struct CalibrationInputs {
  std::vector<std::string> logs;
  std::vector<std::string> damaged;  // "file: reason" for logs cut by --skip-bad
  std::string robot_file;
};

// The YAML text: `motors:` in the drivetrain's calibration format, `fit:` with every
// estimate, its standard deviation and its note; `feedback:` (kp, ki, margin, the model
// and its fit) for the feedback node. Either part may be null (no such runs).
std::string CalibrationYaml(const CalibrationInputs& in, const RobotConfig& nominal,
                            const MotorFitResult* motors, const FeedbackFit* feedback);

// Markdown: inputs, a table per motor (value, sigma, nominal, note), residuals, the
// feedback's model and gains, and the plots (written next to it by calib/plot_calibration.py).
std::string ReportMarkdown(const CalibrationInputs& in, const MotorFitResult* motors,
                           const FeedbackFit* feedback);

std::string ElectricalCsv(const MotorFitResult& motors);
std::string MechanicalCsv(const MotorFitResult& motors);
std::string FightCsv(const FeedbackFit& feedback);

}  // namespace occ::calib
