#include "tools/run_measures.h"

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "common/lcm_log.h"
#include "common/node.h"
#include "drivetrain/drivetrain_model.h"
#include "kinematics/profile.h"
#include "occ/feedback_status_t.hpp"
#include "occ/feedforward_status_t.hpp"
#include "occ/motor_cmd_t.hpp"
#include "occ/motor_state_t.hpp"
#include "occ/sim_truth_t.hpp"
#include "occ/wheel_state_t.hpp"
#include "sim/physics/track.h"

namespace occ::tools {
namespace {

struct Tick {
  bool has_wheel = false, has_truth = false, has_cmd = false;
  double ff_q_motor = NAN, fb_correction_m_s = NAN;
  occ::wheel_state_t wheel;
  occ::sim_truth_t truth;
  occ::motor_cmd_t cmd;
};

// Signed turn of the path over [begin, end]: kinks (left turn = concave, > 0) and arcs
// (convex, < 0).
double TurnWithin(const kin::OffsetPath& path, double begin, double end) {
  double turn = 0.0;
  const auto& pieces = path.pieces();
  for (size_t i = 0; i < pieces.size(); ++i) {
    const kin::PathPiece& p = pieces[i];
    const double s = p.s_begin_m;
    if (s < begin - 1e-9 || s > end + 1e-9) continue;
    if (p.is_arc) {
      turn += p.turn_rad;
    } else if (i > 0 && !pieces[i - 1].is_arc) {
      const Eigen::Vector2d& d0 = pieces[i - 1].dir;
      turn += std::atan2(d0.x() * p.dir.y() - d0.y() * p.dir.x(), d0.dot(p.dir));
    }
  }
  return turn;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// A damaged tail (a recording cut mid-event) ends the log: the events before it are the run.
// A message that does not decode as its channel's type is an error (LogError names it).
void ReadLog(const std::string& file, std::map<int64_t, Tick>* ticks,
             std::vector<occ::motor_state_t>* states) {
  LogReader log(file, LogReader::OnDamage::kEnd);
  while (const lcm::LogEvent* ev = log.Next()) {
    const std::string& ch = ev->channel;
    if (ch == channel::kWheelState) {
      const auto m = log.Decode<occ::wheel_state_t>();
      if (!(*ticks)[m.seq].has_wheel) {
        (*ticks)[m.seq].wheel = m;
        (*ticks)[m.seq].has_wheel = true;
      }
    } else if (ch == channel::kSimTruth) {
      const auto m = log.Decode<occ::sim_truth_t>();
      (*ticks)[m.seq].truth = m, (*ticks)[m.seq].has_truth = true;
    } else if (ch == channel::kMotorCmd) {
      const auto m = log.Decode<occ::motor_cmd_t>();
      (*ticks)[m.seq].cmd = m, (*ticks)[m.seq].has_cmd = true;
    } else if (ch == channel::kFfStatus) {
      const auto m = log.Decode<occ::feedforward_status_t>();
      (*ticks)[m.seq].ff_q_motor = m.q_motor;
    } else if (ch == channel::kFbStatus) {
      const auto m = log.Decode<occ::feedback_status_t>();
      (*ticks)[m.seq].fb_correction_m_s = m.correction_m_s;
    } else if (ch == channel::kMotorState) {
      states->push_back(log.Decode<occ::motor_state_t>());
    }
  }
}

// Per tick with both wheel state and truth: the §8 sample, and beside it the spring
// torques and the commanded and measured wheel speeds (positive = forward).
struct TickSeries {
  std::vector<sim::MeasureSample> samples;
  std::vector<std::array<double, 4>> spring, cmd_speed, meas_speed;
};

TickSeries SeriesOf(const std::map<int64_t, Tick>& ticks, const RobotConfig& robot,
                    RunReport* report) {
  TickSeries out;
  const drivetrain::DrivetrainModel model = drivetrain::ModelFromRobot(robot);
  for (const auto& [seq, t] : ticks) {
    if (!t.has_wheel || !t.has_truth) continue;
    sim::MeasureSample s;
    s.time_s = t.truth.utime * 1e-6;
    for (int m = 0; m < 4; ++m) s.wheel_torque_nm[m] = t.wheel.torque_nm[m];
    s.s_lead_m = t.truth.s_front_m;
    s.s_trail_m = t.truth.s_rear_m;
    out.samples.push_back(s);
    std::array<double, 4> sp{}, cs{}, ms{};
    for (int m = 0; m < 4; ++m) {
      sp[m] = t.truth.spring_torque_nm[m];
      ms[m] = t.wheel.speed_m_s[m];
      cs[m] = t.has_cmd ? drivetrain::MotorToRimSpeed(t.cmd.velocity_rad_s[m], m, model) : NAN;
    }
    out.spring.push_back(sp);
    out.cmd_speed.push_back(cs);
    out.meas_speed.push_back(ms);
    report->series.push_back(
        {s.time_s, s.s_lead_m, s.wheel_torque_nm, sp, ms, t.ff_q_motor, t.fb_correction_m_s});
  }
  return out;
}

// Real distance (Table D.1): the net wheel-centre travel along the profile, the same
// definition as the simulator's tests (sim/physics/run.cc); path_length_m would also count
// the small back-and-forth of the body over a convex apex. Slip from the motor positions.
void DistanceAndSlip(const std::map<int64_t, Tick>& ticks,
                     const std::vector<occ::motor_state_t>& states, const RobotConfig& robot,
                     RunReport* report) {
  const auto& first_truth = ticks.begin()->second.truth;
  const auto& last_truth = ticks.rbegin()->second.truth;
  report->distance_m = 0.5 * ((last_truth.s_front_m - first_truth.s_front_m) +
                              (last_truth.s_rear_m - first_truth.s_rear_m));
  std::array<double, 4> travel{};
  for (int m = 0; m < 4; ++m) {
    travel[m] = states.back().position_rad[m] - states.front().position_rad[m];
  }
  const drivetrain::DrivetrainModel model = drivetrain::ModelFromRobot(robot);
  report->slip = sim::Slip(drivetrain::MotorTravelToWheel(travel, model),
                           robot.geometry.wheel_radius_m, report->distance_m);
}

// Ground truth beside the measure: the same window and baseline on the spring torques.
void SpringPeaks(const TickSeries& t, const sim::EdgeSpan& span, EdgeReport* e) {
  const sim::EdgeMeasures& m = e->torque;
  std::array<std::vector<double>, 4> base;
  const double baseline_start = span.begin_s_m - sim::kEdgeMargin_m - sim::kBaselineTravel_m;
  for (size_t k = 0; k < m.window_begin; ++k) {
    if (t.samples[k].s_lead_m < baseline_start) continue;
    for (int i = 0; i < 4; ++i) base[i].push_back(std::abs(t.spring[k][i]));
  }
  for (size_t k = m.window_begin; k < m.window_end; ++k) {
    for (int i = 0; i < 4; ++i) {
      e->spring_abs_peak_nm = std::max(e->spring_abs_peak_nm, std::abs(t.spring[k][i]));
      e->spring_peak_nm = std::max(e->spring_peak_nm, std::abs(t.spring[k][i]) - Median(base[i]));
    }
  }
}

// RMS relative speed error per pair over the window, where the command is meaningful (a
// stopped motor has none).
void SpeedErrors(const TickSeries& t, EdgeReport* e) {
  double sq_front = 0, sq_rear = 0;
  int n = 0;
  for (size_t k = e->torque.window_begin; k < e->torque.window_end; ++k) {
    const double cf = 0.5 * (t.cmd_speed[k][0] + t.cmd_speed[k][1]);
    const double cr = 0.5 * (t.cmd_speed[k][2] + t.cmd_speed[k][3]);
    const double mf = 0.5 * (t.meas_speed[k][0] + t.meas_speed[k][1]);
    const double mr = 0.5 * (t.meas_speed[k][2] + t.meas_speed[k][3]);
    if (std::isfinite(cf) && std::abs(cf) > 1e-5 && std::isfinite(cr) && std::abs(cr) > 1e-5) {
      sq_front += std::pow((cf - mf) / cf, 2);
      sq_rear += std::pow((cr - mr) / cr, 2);
      ++n;
    }
  }
  if (n > 0) {
    e->speed_error_front = std::sqrt(sq_front / n);
    e->speed_error_rear = std::sqrt(sq_rear / n);
  }
}

EdgeReport EdgeOf(const kin::OffsetPath& path, const sim::EdgeSpan& span, const TickSeries& t) {
  EdgeReport e;
  e.begin_s_m = span.begin_s_m;
  e.end_s_m = span.end_s_m;
  const double turn_deg = TurnWithin(path, span.begin_s_m, span.end_s_m) * 180.0 / M_PI;
  e.gamma_deg = 180.0 - turn_deg;
  e.kind = turn_deg > 0 ? "concave" : "convex";
  const auto measured = sim::MeasureEdge(t.samples, {span.begin_s_m, span.end_s_m});
  if (measured) {
    e.measured = true;
    e.torque = *measured;
    SpringPeaks(t, span, &e);
    SpeedErrors(t, &e);
  }
  return e;
}

}  // namespace

RunReport MeasureRun(const std::string& log, const std::string& track_file,
                     const RobotConfig& robot) {
  RunReport report;
  report.log_file = log;
  report.track_file = track_file;
  const sim::Track track = sim::LoadTrack(track_file);
  const kin::OffsetPath path(kin::ProfileFromSpec(track.spec), robot.geometry.wheel_radius_m);

  std::map<int64_t, Tick> ticks;
  std::vector<occ::motor_state_t> states;
  ReadLog(log, &ticks, &states);
  if (states.size() < 2)
    throw std::runtime_error(log + ": fewer than two OCC_MOTOR_STATE messages");
  const TickSeries series = SeriesOf(ticks, robot, &report);
  if (series.samples.empty()) {
    throw std::runtime_error(log + ": no tick has both OCC_WHEEL_STATE and OCC_SIM_TRUTH");
  }
  report.ticks = static_cast<int64_t>(series.samples.size());
  report.sim_time_s = series.samples.back().time_s - series.samples.front().time_s;
  DistanceAndSlip(ticks, states, robot, &report);
  for (const sim::EdgeSpan& span : sim::CornerEdges(path, robot.geometry.wheel_distance_m)) {
    report.edges.push_back(EdgeOf(path, span, series));
  }
  return report;
}

namespace {

// One edge's object: kind, gamma, window and, if measured, its measures.
nlohmann::ordered_json EdgeJson(const EdgeReport& e) {
  nlohmann::ordered_json j = {{"kind", e.kind},
                              {"gamma_deg", e.gamma_deg},
                              {"begin_s_m", e.begin_s_m},
                              {"end_s_m", e.end_s_m},
                              {"measured", e.measured}};
  if (!e.measured) return j;
  j["window_begin_time_s"] = e.torque.window_begin_time_s;
  j["window_end_time_s"] = e.torque.window_end_time_s;
  j["peak_torque_nm"] = e.torque.edge_peak_nm;
  j["abs_peak_torque_nm"] = e.torque.peak_abs_nm;
  j["peak_motor"] = e.torque.peak_motor;
  j["fight_torque_nm"] = e.torque.fight_nm;
  j["fight_abs_torque_nm"] = e.torque.fight_abs_nm;
  j["common_torque_nm"] = e.torque.common_nm;
  j["spring_peak_torque_nm"] = e.spring_peak_nm;
  j["spring_abs_peak_torque_nm"] = e.spring_abs_peak_nm;
  j["speed_error_front_percent"] = 100.0 * e.speed_error_front;
  j["speed_error_rear_percent"] = 100.0 * e.speed_error_rear;
  return j;
}

}  // namespace

// nlohmann::json escapes the paths and writes a NaN or infinite measure as null (JSON has
// no NaN); numbers keep their full precision.
std::string ToJson(const RunReport& r) {
  nlohmann::ordered_json j = {{"log", r.log_file},
                              {"track", r.track_file},
                              {"ticks", r.ticks},
                              {"sim_time_s", r.sim_time_s},
                              {"distance_m", r.distance_m},
                              {"slip_percent", 100.0 * r.slip},
                              {"edges", nlohmann::ordered_json::array()}};
  for (const EdgeReport& e : r.edges) j["edges"].push_back(EdgeJson(e));
  return j.dump(2) + "\n";
}

std::string SeriesCsv(const RunReport& r) {
  std::ostringstream o;
  o.precision(8);
  o << "time_s,s_front_m";
  for (const char* what : {"torque", "spring"}) {
    for (const char* w : {"fl", "fr", "rr", "rl"}) o << "," << what << "_" << w << "_nm";
  }
  for (const char* w : {"fl", "fr", "rr", "rl"}) o << ",speed_" << w << "_m_s";
  o << ",ff_q_motor,fb_correction_m_s\n";
  for (const SeriesRow& row : r.series) {
    o << row.time_s << "," << row.s_front_m;
    for (double v : row.torque_nm) o << "," << v;
    for (double v : row.spring_nm) o << "," << v;
    for (double v : row.speed_m_s) o << "," << v;
    o << "," << row.ff_q_motor << "," << row.fb_correction_m_s << "\n";
  }
  return o.str();
}

}  // namespace occ::tools
