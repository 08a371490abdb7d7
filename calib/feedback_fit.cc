#include "calib/feedback_fit.h"

#include <ceres/ceres.h>
#include <ceres/covariance.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "calib/solver_util.h"
#include "drivetrain/drivetrain_model.h"
#include "feedforward/feedforward_controller.h"
#include "feedforward/feedforward_lcm.h"

namespace occ::calib {
namespace {

constexpr int kSideFront[2] = {kFrontLeft, kFrontRight};
constexpr int kSideRear[2] = {kRearLeft, kRearRight};
constexpr size_t kMaxRows = 20000;
constexpr double kArmingAverageS = 0.05;  // torques at an announcement: mean over ~50 ms
constexpr double kLimitFraction = 0.9;    // ticks with a wheel above 90 % of the rating are out

struct Sample {
  double t_s, travel_m, torque_nm;
  double compared_nm;  // what the controller compares: filtered, compensated front - rear
  int side;
  size_t group;  // crossing and side: its own offset
};

ff::FeedforwardConfig TableConfig(const RobotConfig& robot) {
  ff::FeedforwardConfig c;
  c.mode = ff::Mode::kExact;
  c.wheel_radius_m = robot.geometry.wheel_radius_m;
  c.wheel_distance_m = robot.geometry.wheel_distance_m;
  return c;
}

// What Extract carries from tick to tick of one run.
struct RunState {
  std::unique_ptr<ff::FeedforwardController> table[2];  // per side
  size_t next_obstacle = 0;
  int direction = 1;
  int crossing[2] = {-1, -1};
  std::array<double, kNumWheels> wheel_cmd{}, average{}, compared{};
  std::array<double, 2> armed[2] = {};  // front, rear torque at the announcement, per side
  const occ::wheel_state_t* filtered_last = nullptr;  // the controller's previous state
};

// The controller's filter of the compared torques (it rejects non-finite states): the
// rotor's acceleration torque removed, then the first-order low-pass at filter_hz.
void FilterCompared(const occ::wheel_state_t& w, const RobotConfig& robot, double filter_hz,
                    RunState* st) {
  const double r = robot.geometry.wheel_radius_m, gear = robot.gear_ratio;
  const double rotor_wheel = robot.motor.rotor_inertia_kg_m2 * gear * gear;
  bool finite = true;
  for (int i = 0; i < kNumWheels; ++i) {
    finite = finite && std::isfinite(w.torque_nm[i]) && std::isfinite(w.speed_m_s[i]);
  }
  if (!finite) return;
  const occ::wheel_state_t* last = st->filtered_last;
  const double dtf = last ? (w.utime - last->utime) * 1e-6 : 0.0;
  const bool first = last == nullptr || dtf <= 0.0 || dtf > 1.0;
  const double a = first ? 1.0 : 1.0 - std::exp(-2.0 * M_PI * filter_hz * dtf);
  for (int i = 0; i < kNumWheels; ++i) {
    const double accel = first ? 0.0 : (w.speed_m_s[i] - last->speed_m_s[i]) / r / dtf;
    st->compared[i] += a * (w.torque_nm[i] - rotor_wheel * accel - st->compared[i]);
  }
  st->filtered_last = &w;
}

// Tick k's spring torques (the torque that accelerates the rotor is not the spring's, as
// the feedback does); false if the tick is not a valid step from tick k - 1.
bool SpringTorques(const RunData& run, size_t k, double dt, const RobotConfig& robot,
                   std::array<double, kNumWheels>* torque) {
  const double r = robot.geometry.wheel_radius_m, gear = robot.gear_ratio;
  const double rotor_wheel = robot.motor.rotor_inertia_kg_m2 * gear * gear;
  const occ::wheel_state_t& w = run.wheel[k];
  const bool step = k > 0 && dt > 0.0 && dt <= 0.1;
  bool valid = step;
  for (int i = 0; step && i < kNumWheels; ++i) {
    const occ::wheel_state_t& prev = run.wheel[k - 1];
    valid = valid && w.valid[i] && std::isfinite(w.torque_nm[i]) && std::isfinite(w.speed_m_s[i]);
    (*torque)[i] = w.torque_nm[i] - rotor_wheel * (w.speed_m_s[i] - prev.speed_m_s[i]) / r / dt;
  }
  return valid;
}

// The announcements up to tick w: each side's table arms on the profile, and a new
// crossing (its own offset group) starts.
void Announce(const RunData& run, const occ::wheel_state_t& w, size_t group_base, size_t* groups,
              size_t* crossings, RunState* st) {
  while (st->next_obstacle < run.obstacles.size() &&
         run.obstacles[st->next_obstacle].utime <= w.utime) {
    const ff::Obstacle o = ff::FromLcm(run.obstacles[st->next_obstacle++]);
    st->direction = o.direction >= 0 ? 1 : -1;
    for (int side = 0; side < 2; ++side) {
      if (!st->table[side]->Announce(o).empty()) continue;  // the node rejects it too
      // The table starts from the encoders as they are: the wind-up the springs hold
      // now is not in its travel, so its torques are the fight's zero (README).
      st->armed[side] = {st->average[kSideFront[side]], st->average[kSideRear[side]]};
      ++st->crossing[side];
      if (side == 0) ++*crossings;
      *groups = std::max(*groups, group_base + 2 * static_cast<size_t>(st->crossing[side] + 1));
    }
  }
}

// Each side's sample at a valid tick: its table's status gives the leader, the profile's
// ratio and the follower's travel beyond the geometry's (cam error).
void SideSamples(const occ::wheel_state_t& w, double dt,
                 const std::array<double, kNumWheels>& torque, const RobotConfig& robot,
                 size_t group_base, RunState* st, std::vector<Sample>* out) {
  const double r = robot.geometry.wheel_radius_m;
  const double rating = robot.wheel_torque_rating_nm;
  for (int side = 0; side < 2; ++side) {
    const int f = kSideFront[side], b = kSideRear[side];
    WheelState state;
    state.angle_rad = {w.angle_rad[f], w.angle_rad[f], w.angle_rad[b], w.angle_rad[b]};
    state.speed_m_s = {w.speed_m_s[f], w.speed_m_s[f], w.speed_m_s[b], w.speed_m_s[b]};
    state.valid = {true, true, true, true};
    WheelSetpoints plan;
    plan.enable = true;
    const std::array<double, kNumWheels>& cmd = st->wheel_cmd;
    plan.speed_m_s = {cmd[f] * r, cmd[f] * r, cmd[b] * r, cmd[b] * r};
    const ff::Output o = st->table[side]->Step(plan, &state, dt);
    const ff::Status& s = o.status;
    // At the current limit the drive is no longer a speed source: the wind-up goes on
    // while the torque stays (the plot's knee at the rating).
    const bool limited = std::abs(w.torque_nm[f]) > kLimitFraction * rating ||
                         std::abs(w.torque_nm[b]) > kLimitFraction * rating;
    if (limited || st->crossing[side] < 0 || !s.active || !std::isfinite(s.cam_error_m) ||
        std::abs(plan.speed_m_s[0]) + std::abs(plan.speed_m_s[2]) < 1e-4) {
      continue;
    }
    // Follower torque minus what the leader's wind-up moves the geometry by (README).
    const double q = s.q_motor_profile;  // physical rear / front
    const bool front_leads = s.leader == 0;
    const double rho = front_leads ? q : (q != 0.0 ? 1.0 / q : 0.0);
    const double tf = torque[f] - st->armed[side][0], tb = torque[b] - st->armed[side][1];
    const double fight = front_leads ? tb - rho * tf : tf - rho * tb;
    const double e = st->direction * (st->compared[f] - st->compared[b]);
    out->push_back({w.utime * 1e-6, st->direction * s.cam_error_m, fight, e, side,
                    group_base + 2 * static_cast<size_t>(st->crossing[side]) + side});
  }
}

// One run: per side, the encoders' wheel angles go through that side's own feedforward
// table, as if both wheels of a pair were the side's (the motor commands give the plan's
// direction); its status gives the leader, the profile's ratio and the follower's travel
// beyond the geometry's (cam error).
// Beside the fight, every sample carries the torque difference the feedback compares, run
// through the controller's own processing (feedback::FeedbackController::FilterTorques:
// the rotor's acceleration torque removed, then the first-order low-pass at filter_hz, on
// every finite wheel state): the margin is set from its noise (README).
void Extract(const RunData& run, const RobotConfig& robot, double filter_hz, size_t* groups,
             std::vector<Sample>* out, size_t* crossings) {
  if (run.obstacles.empty() || run.wheel.size() < 2 || run.cmd.empty()) return;
  std::map<int64_t, const occ::motor_cmd_t*> cmd_by_seq;
  for (const occ::motor_cmd_t& c : run.cmd) cmd_by_seq[c.seq] = &c;
  const drivetrain::DrivetrainModel model = drivetrain::ModelFromRobot(robot);
  RunState st;
  for (auto& t : st.table) t = std::make_unique<ff::FeedforwardController>(TableConfig(robot));
  const size_t group_base = *groups;
  for (size_t k = 0; k < run.wheel.size(); ++k) {
    const occ::wheel_state_t& w = run.wheel[k];
    const double dt = k == 0 ? 0.0 : (w.utime - run.wheel[k - 1].utime) * 1e-6;
    FilterCompared(w, robot, filter_hz, &st);
    // The command answering this tick drives the next step (held if it was not recorded).
    const auto it = cmd_by_seq.find(w.seq);
    if (it != cmd_by_seq.end()) {
      for (int i = 0; i < kNumWheels; ++i) {
        st.wheel_cmd[i] = it->second->enable ? drivetrain::MotorTravelToWheel(
                                                   it->second->velocity_rad_s[i], i, model)
                                             : 0.0;
      }
    }
    std::array<double, kNumWheels> torque{};
    const bool valid = SpringTorques(run, k, dt, robot, &torque);
    Announce(run, w, group_base, groups, crossings, &st);
    if (!valid) continue;
    const double alpha = 1.0 - std::exp(-dt / kArmingAverageS);
    for (int i = 0; i < kNumWheels; ++i) st.average[i] += alpha * (torque[i] - st.average[i]);
    SideSamples(w, dt, torque, robot, group_base, &st, out);
  }
}

// One side's compared torque difference about its centred mean over +-half_ticks, within
// contiguous stretches of one crossing (a gap longer than 1.5 ticks ends a stretch): what
// varies faster than that window. Ticks without a full window are left out.
std::vector<double> FastPart(const std::vector<Sample>& s, int side, double tick_s,
                             size_t half_ticks) {
  std::vector<double> out;
  std::vector<size_t> stretch;
  auto flush = [&]() {
    if (stretch.size() >= 2 * half_ticks + 1) {
      std::vector<double> sum(stretch.size() + 1, 0.0);  // prefix sums
      for (size_t j = 0; j < stretch.size(); ++j) sum[j + 1] = sum[j] + s[stretch[j]].compared_nm;
      for (size_t j = half_ticks; j + half_ticks < stretch.size(); ++j) {
        const double mean =
            (sum[j + half_ticks + 1] - sum[j - half_ticks]) / double(2 * half_ticks + 1);
        out.push_back(s[stretch[j]].compared_nm - mean);
      }
    }
    stretch.clear();
  };
  for (size_t k = 0; k < s.size(); ++k) {
    if (s[k].side != side) continue;
    if (!stretch.empty()) {
      const Sample& last = s[stretch.back()];
      if (last.group != s[k].group || s[k].t_s - last.t_s > 1.5 * tick_s) flush();
    }
    stretch.push_back(k);
  }
  flush();
  return out;
}

// v to `digits` significant digits, the double nearest the decimal (as printf's %.3g
// and reading it back give): an integer times or over an exact power of ten.
double RoundSignificant(double v, int digits) {
  if (!(v != 0.0) || !std::isfinite(v)) return v;
  const int shift = digits - 1 - static_cast<int>(std::floor(std::log10(std::abs(v))));
  const double scale = std::pow(10.0, std::abs(shift));
  return shift >= 0 ? std::round(v * scale) / scale : std::round(v / scale) * scale;
}

double RobustSigma(std::vector<double> v) {
  if (v.empty()) return 0.0;
  auto median = [](std::vector<double>* x) {
    std::nth_element(x->begin(), x->begin() + x->size() / 2, x->end());
    return (*x)[x->size() / 2];
  };
  const double m = median(&v);
  for (double& x : v) x = std::abs(x - m);
  return 1.4826 * median(&v);
}

// The median tick of the runs' wheel states (0.002 s without any).
double MedianTick(const std::vector<RunData>& runs) {
  std::vector<double> ticks;
  for (const RunData& run : runs) {
    for (size_t k = 1; k < run.wheel.size(); ++k) {
      ticks.push_back((run.wheel[k].utime - run.wheel[k - 1].utime) * 1e-6);
    }
  }
  if (ticks.empty()) return 0.002;
  std::nth_element(ticks.begin(), ticks.begin() + ticks.size() / 2, ticks.end());
  return ticks[ticks.size() / 2];
}

// Step 1, seed and extract: G at the robot file's k/r, the samples of every obstacle run,
// and the loop's small lags: the feedback's first-order torque filter; a set-point
// computed from tick k's torques reaches the drive with tick k + 1's step and shows in
// tick k + 2; the drive's speed loop on the rotor (J_m R / (k_t kp_v)) and its speed filter.
std::vector<Sample> SeedAndExtract(const std::vector<RunData>& runs, const RobotConfig& robot,
                                   const FeedbackFitOptions& o, double tick_s, size_t* groups,
                                   FeedbackFit* fit) {
  fit->zero_rad_s = o.zero_rad_s;
  fit->stiffness.key = kStiffnessParam.key;
  fit->stiffness.nominal = robot.drivetrain_stiffness_nm_rad / robot.geometry.wheel_radius_m;
  fit->stiffness.value = fit->stiffness.nominal;
  std::vector<Sample> samples;
  for (const RunData& run : runs) {
    const size_t before = samples.size();
    Extract(run, robot, o.filter_hz, groups, &samples, &fit->crossings);
    if (samples.size() > before) ++fit->obstacle_runs;
  }
  fit->samples = samples.size();
  const MotorParams& m = robot.motor;
  fit->lag_filter_s = o.filter_hz > 0.0 ? 1.0 / (2.0 * M_PI * o.filter_hz) : 0.0;
  fit->lag_ticks_s = 2.0 * tick_s;
  fit->lag_drive_s = m.rotor_inertia_kg_m2 * m.resistance_ohm /
                     (m.torque_constant_nm_a * robot.controller.kp_v_s_rad);
  fit->lag_speed_filter_s = robot.controller.speed_filter_s;
  fit->lag_sum_s =
      fit->lag_filter_s + fit->lag_ticks_s + fit->lag_drive_s + fit->lag_speed_filter_s;
  double lo = 0.0, hi = 0.0;
  for (size_t k = 0; k < samples.size(); ++k) {
    lo = k == 0 ? samples[k].travel_m : std::min(lo, samples[k].travel_m);
    hi = k == 0 ? samples[k].travel_m : std::max(hi, samples[k].travel_m);
  }
  fit->travel_span_m = hi - lo;
  return samples;
}

// Step 2, check identifiability: enough ticks of crossings, and a mismatched travel that
// spans enough to show the stiffness; false, with the note, if not.
bool CheckIdentifiability(const FeedbackFitOptions& o, FeedbackFit* fit) {
  if (fit->samples < 200) {
    fit->note =
        Fmt("not fitted: %.0f ticks of obstacle crossings; needs >= 200 (an obstacle run with "
            "announcements, wheel states and motor commands)",
            double(fit->samples));
    return false;
  }
  if (fit->travel_span_m < o.min_travel_span_m) {
    fit->note =
        Fmt("not fitted: the mismatched travel spans %.3f mm, needs >= %.2f mm (a run with the "
            "feedback active keeps the fight too small: record one without it)",
            fit->travel_span_m * 1e3, o.min_travel_span_m * 1e3);
    return false;
  }
  return true;
}

// Step 3, build the problem, solve and read the covariance, twice: the second pass
// weights the residuals with the first's RMS. G in kStiffnessParam's units, an offset per
// crossing and side; `res` gets the residuals at the solution [N m].
ceres::Solver::Summary SolveStiffness(const std::vector<Sample>& samples, size_t groups,
                                      const FeedbackFitOptions& o, std::vector<double>* res,
                                      FeedbackFit* fit) {
  double g = kStiffnessParam.ToSolver(fit->stiffness.nominal);
  std::vector<double> offsets(groups, 0.0);
  double sigma = 0.05;
  res->assign(samples.size(), 0.0);
  ceres::Solver::Summary summary;
  for (int pass = 0; pass < 2; ++pass) {
    ceres::Problem problem;
    for (const Sample& s : samples) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<FightResidual, 1, 1, 1>(
                                   new FightResidual{s.travel_m, s.torque_nm, 1.0 / sigma}),
                               new ceres::HuberLoss(o.huber_sigmas), &g, &offsets[s.group]);
    }
    SetBounds(&problem, &g, kStiffnessParam, fit->stiffness.nominal);
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = 50;
    Progress progress("feedback pass " + std::to_string(pass + 1), o.progress);
    so.callbacks.push_back(&progress);
    so.update_state_every_iteration = true;
    ceres::Solve(so, &problem, &summary);
    fit->iterations += static_cast<int>(summary.iterations.size());
    for (size_t k = 0; k < samples.size(); ++k) {
      const Sample& s = samples[k];
      (*res)[k] = Evaluate(FightResidual{s.travel_m, s.torque_nm, 1.0}, g, offsets[s.group]);
    }
    sigma = std::max(1e-4, Rms(*res));
    if (pass == 1) {
      ceres::Covariance::Options co;
      co.algorithm_type = ceres::DENSE_SVD;
      ceres::Covariance cov(co);
      std::vector<std::pair<const double*, const double*>> blocks = {{&g, &g}};
      double var = 0.0;
      if (cov.Compute(blocks, &problem) && cov.GetCovarianceBlock(&g, &g, &var)) {
        fit->stiffness.sigma = std::sqrt(std::max(0.0, var)) * kStiffnessParam.si_per_unit *
                               std::sqrt(AutocorrelationTime(*res));
      }
    }
  }
  fit->rms_nm = Rms(*res);
  fit->stiffness.value = kStiffnessParam.ToSi(g);
  return summary;
}

// Step 4, the gains: the rotor (J_m N^2 at the wheel) on the fitted stiffness (G r at the
// wheel) is the mode where torque from current stops being the spring's; the crossover
// stays below it and below 1 / (lag_ratio T_sum).
void DesignGains(const RobotConfig& robot, const FeedbackFitOptions& o, FeedbackFit* fit) {
  const MotorParams& m = robot.motor;
  const double rotor_wheel = m.rotor_inertia_kg_m2 * robot.gear_ratio * robot.gear_ratio;
  fit->mode_rad_s = std::sqrt(fit->stiffness.value * robot.geometry.wheel_radius_m / rotor_wheel);
  const double by_lags = 1.0 / (o.lag_ratio * fit->lag_sum_s);
  const double by_mode = o.mode_ratio * fit->mode_rad_s;
  if (o.crossover_rad_s > 0.0) {
    fit->crossover_rad_s = o.crossover_rad_s;
    fit->crossover_rule = "given";
  } else if (by_lags <= by_mode) {
    fit->crossover_rad_s = by_lags;
    fit->crossover_rule = Fmt("1/(%.0f T_sum), T_sum = %.1f ms", o.lag_ratio, fit->lag_sum_s * 1e3);
  } else {
    fit->crossover_rad_s = by_mode;
    fit->crossover_rule =
        Fmt("%.2f x the drivetrain mode %.1f rad/s", o.mode_ratio, fit->mode_rad_s);
  }
  // Three significant digits: G is known to ~1 % (its sigma), and more digits would only
  // carry the recording's accidents (a few ticks the recorder lost) into the controller.
  // Rounded here, so that the file, the report and stdout carry the gains the controller
  // gets; ki = z times the kp used.
  fit->kp_m_s_per_nm = RoundSignificant(fit->crossover_rad_s / fit->stiffness.value, 3);
  fit->kp_sigma = fit->kp_m_s_per_nm * fit->stiffness.sigma / fit->stiffness.value;
  fit->ki_m_s_per_nm_s = RoundSignificant(o.zero_rad_s * fit->kp_m_s_per_nm, 3);
}

// Step 5, the margin: the noise floor of what the controller compares (README): per side,
// the compared difference's part faster than the loop (about its centred mean over
// +-1/omega_c), robust sigma; the noisier side sets it (one margin serves both).
void SetMargin(const std::vector<Sample>& samples, double tick_s, const FeedbackFitOptions& o,
               FeedbackFit* fit) {
  const size_t half_ticks =
      std::max<size_t>(1, static_cast<size_t>(std::lround(1.0 / (fit->crossover_rad_s * tick_s))));
  fit->noise_window_s = (2 * half_ticks + 1) * tick_s;
  for (int side = 0; side < 2; ++side) {
    fit->noise_side_nm[side] = RobustSigma(FastPart(samples, side, tick_s, half_ticks));
  }
  fit->noise_nm = std::max(fit->noise_side_nm[0], fit->noise_side_nm[1]);
  fit->margin_sigmas = o.margin_sigmas;
  fit->margin_nm = RoundSignificant(o.margin_sigmas * fit->noise_nm, 3);
}

// Step 6, the report's rows: every stride-th tick of each side (a plain stride over the
// interleaved sides aliases).
void AddRows(const std::vector<Sample>& samples, const std::vector<double>& res, FeedbackFit* fit) {
  const size_t stride = std::max<size_t>(1, samples.size() / kMaxRows);
  size_t count[2] = {0, 0};
  for (size_t k = 0; k < samples.size(); ++k) {
    const Sample& s = samples[k];
    if (count[s.side]++ % stride != 0) continue;
    fit->rows.push_back({s.t_s, s.side, s.travel_m, s.torque_nm, s.torque_nm - res[k]});
  }
}

}  // namespace

FeedbackFit FitFeedback(const std::vector<RunData>& runs, const RobotConfig& robot,
                        const FeedbackFitOptions& o) {
  FeedbackFit fit;
  size_t groups = 0;
  const double tick_s = MedianTick(runs);
  const std::vector<Sample> samples = SeedAndExtract(runs, robot, o, tick_s, &groups, &fit);
  if (!CheckIdentifiability(o, &fit)) return fit;
  std::vector<double> res;
  const ceres::Solver::Summary summary = SolveStiffness(samples, groups, o, &res, &fit);
  fit.stiffness.fitted = summary.IsSolutionUsable();
  if (!fit.stiffness.fitted) {
    fit.note = "not fitted: the solver failed: " + summary.BriefReport();
    fit.stiffness.value = fit.stiffness.nominal;
    return fit;
  }
  fit.fitted = true;
  DesignGains(robot, o, &fit);
  SetMargin(samples, tick_s, o, &fit);
  fit.note = Fmt("%.0f ticks over ", double(samples.size()), 0.0) + std::to_string(fit.crossings) +
             " crossings in " + std::to_string(fit.obstacle_runs) +
             " run(s); mismatched travel spans " + Fmt("%.2f mm", fit.travel_span_m * 1e3);
  AddRows(samples, res, &fit);
  return fit;
}

}  // namespace occ::calib
