// The measures of docs/DESIGN.md §8 for one recorded simulator run (an LCM log), using the
// same code as the simulator's tests (sim/physics/measures.h): edge peaks, front/rear
// fight, common-mode part, spring-torque ground truth, slip and speed accuracy.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "common/robot_config.h"
#include "sim/physics/measures.h"

namespace occ::tools {

struct EdgeReport {
  std::string kind;        // "concave" or "convex" (by the edge's total turn)
  double gamma_deg = 0.0;  // interior angle: 180° − total turn of the path
  double begin_s_m = 0.0, end_s_m = 0.0;
  bool measured = false;        // false: the run does not cover the window and its baseline
  sim::EdgeMeasures torque;     // from the motor controllers' currents (the measure)
  double spring_peak_nm = 0.0;  // ground truth: max |spring torque| − baseline median
  double spring_abs_peak_nm = 0.0;
  double speed_error_front = 0.0;  // RMS relative speed error over the window
  double speed_error_rear = 0.0;
};

// One row per tick for plots: what the report draws, without decoding the log again.
struct SeriesRow {
  double time_s = 0.0, s_front_m = 0.0;
  std::array<double, 4> torque_nm{}, spring_nm{}, speed_m_s{};
  double ff_q_motor = NAN;  // NaN where no feedforward status was logged
  double fb_correction_m_s = NAN;
};

struct RunReport {
  std::string log_file, track_file;
  int64_t ticks = 0;
  double sim_time_s = 0.0;
  double distance_m = 0.0;  // ground truth: net wheel-centre travel along the profile
  double slip = 0.0;        // Table D.1 method, fraction
  std::vector<EdgeReport> edges;
  std::vector<SeriesRow> series;
};

// Reads `log` (OCC_WHEEL_STATE, OCC_SIM_TRUTH, OCC_MOTOR_STATE, OCC_MOTOR_CMD) and the
// track it ran on. Throws std::runtime_error naming the file (and byte offset) on a
// missing or corrupt log, a missing channel, or a bad track.
RunReport MeasureRun(const std::string& log, const std::string& track, const RobotConfig& robot);

std::string ToJson(const RunReport& report);
// time_s,s_front_m,torque_{fl,fr,rr,rl}_nm,spring_..._nm,speed_..._m_s,ff_q_motor,fb_correction_m_s
std::string SeriesCsv(const RunReport& report);

}  // namespace occ::tools
