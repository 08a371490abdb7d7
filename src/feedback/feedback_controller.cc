#include "feedback/feedback_controller.h"

#include <algorithm>
#include <cmath>

namespace occ::feedback {
namespace {

constexpr int kFront[2] = {0, 1};  // per side: left = FL, right = FR
constexpr int kRear[2] = {3, 2};   //           left = RL, right = RR

bool AllFinite(const std::array<double, 4>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

double Deadband(double e, double margin) {
  if (e > margin) return e - margin;
  if (e < -margin) return e + margin;
  return 0.0;
}

}  // namespace

FeedbackController::FeedbackController(const Config& config) : config_(config) {}

void FeedbackController::Reset() {
  have_state_ = false;
  integral_ = {};
  correction_ = {};
  previous_state_utime_ = -1;
  step_clock_.Restart();
}

bool FeedbackController::OnWheelState(const WheelState& state) {
  if (!AllFinite(state.torque_nm) || !AllFinite(state.speed_m_s)) return false;
  FilterTorques(state);
  last_state_ = state;
  have_state_ = true;
  return true;
}

void FeedbackController::FilterTorques(const WheelState& state) {
  // Torque from current includes the torque that accelerates the rotor (J_m N² at the
  // wheel); remove it, then low-pass: otherwise the loop reads its own corrections
  // back as torque and oscillates at half the loop rate (docs/DESIGN.md §6).
  const double dt_s =
      previous_state_utime_ < 0 ? 0.0 : (state.utime - previous_state_utime_) * 1e-6;
  const bool first = previous_state_utime_ < 0 || dt_s <= 0.0 || dt_s > 1.0;
  const double alpha = first ? 1.0 : 1.0 - std::exp(-2.0 * M_PI * config_.filter_hz * dt_s);
  for (int i = 0; i < 4; ++i) {
    double accel_torque = 0.0;
    if (!first) {
      const double wheel_accel = (state.speed_m_s[i] - previous_speed_m_s_[i]) /
                                 config_.wheel_radius_m / dt_s;  // [rad/s²]
      accel_torque = config_.rotor_inertia_wheel_kg_m2 * wheel_accel;
    }
    const double compensated = state.torque_nm[i] - accel_torque;
    filtered_torque_nm_[i] += alpha * (compensated - filtered_torque_nm_[i]);
    previous_speed_m_s_[i] = state.speed_m_s[i];
  }
  previous_state_utime_ = state.utime;
}

WheelSetpoints FeedbackController::Step(const WheelSetpoints& in, Status* status) {
  *status = Status{};
  const double dt_s = step_clock_.Advance(in.utime);
  if (!have_state_ || in.utime - last_state_.utime > config_.stale_timeout_s * 1e6) {
    status->reason = "stale";
    integral_ = {};
    correction_ = {};
    return in;
  }
  if (!AllFinite(in.speed_m_s)) {
    status->reason = "non-finite";
    return in;
  }
  for (bool v : last_state_.valid) {
    if (!v) {
      status->reason = "invalid wheel";
      return in;
    }
  }
  if (!in.enable) {
    status->reason = "disabled";
    integral_ = {};
    correction_ = {};
    return in;
  }
  return config_.mode == Mode::kThesis ? StepThesis(in, status) : StepDefault(in, dt_s, status);
}

WheelSetpoints FeedbackController::StepThesis(const WheelSetpoints& in, Status* status) const {
  // App. C.2 with wheel-side torques (positive = forward): front sum minus rear sum.
  const auto& t = last_state_.torque_nm;
  const double dtorque = (t[0] + t[1]) - (t[2] + t[3]);
  WheelSetpoints out = in;
  status->torque_diff_nm = dtorque;
  status->leader = 0;
  if (std::abs(dtorque) > config_.thesis_margin_nm) {
    const double dv = config_.thesis_delta_vel_m_s_per_nm * dtorque;
    out.speed_m_s[2] += dv;
    out.speed_m_s[3] += dv;
    status->active = true;
    status->correction_m_s = dv;
  }
  return out;
}

// One side's PI step. e_nm: compensated τ_front − τ_rear in the direction of travel;
// lead_m_s ≥ 0 the larger input speed, diff_m_s the input's front-minus-rear speed (both
// in the direction of travel). Returns u, the speed difference to take off (+: front).
double FeedbackController::CorrectSide(int side, double e_nm, double lead_m_s, double diff_m_s,
                                       double dt_s) {
  const double err = Deadband(e_nm, config_.margin_nm);
  // The reachable u keeps the follower in [(1 − max_slowdown)·lead, lead].
  const double span = config_.max_slowdown * lead_m_s;
  const double u_min = diff_m_s - span, u_max = diff_m_s + span;
  const double increment = config_.ki_m_s_per_nm_s * err * dt_s;
  const double unclamped = config_.kp_m_s_per_nm * err + integral_[side] + increment;
  // Anti-windup: integrate only while that does not push u further past its limits.
  const bool stuck = (unclamped > u_max && err > 0) || (unclamped < u_min && err < 0);
  if (!stuck) integral_[side] += increment;
  integral_[side] = std::clamp(integral_[side], u_min - span, u_max + span);
  const double target = std::clamp(config_.kp_m_s_per_nm * err + integral_[side], u_min, u_max);
  const double max_step = config_.max_rate_m_s2 * dt_s;
  correction_[side] += std::clamp(target - correction_[side], -max_step, max_step);
  correction_[side] = std::clamp(correction_[side], u_min, u_max);
  return correction_[side];
}

WheelSetpoints FeedbackController::StepDefault(const WheelSetpoints& in, double dt_s,
                                               Status* status) {
  WheelSetpoints out = in;
  double diff_sum = 0.0, correction_sum = 0.0;
  int rear_leads = 0;
  bool active = false;
  for (int side = 0; side < 2; ++side) {
    const int f = kFront[side], r = kRear[side];
    // Direction of travel from the faster input wheel; speeds below in that direction.
    const double fast =
        std::abs(in.speed_m_s[f]) >= std::abs(in.speed_m_s[r]) ? in.speed_m_s[f] : in.speed_m_s[r];
    const double direction = fast >= 0.0 ? 1.0 : -1.0;
    const double lead = std::abs(fast);
    // The pair that is commanded too fast for the geometry does more of the work.
    const double e = (filtered_torque_nm_[f] - filtered_torque_nm_[r]) * direction;
    diff_sum += e;
    if (lead < config_.min_speed_m_s) {
      status->reason = "resting";
      integral_[side] = 0.0;
      correction_[side] = 0.0;
      continue;
    }
    const double diff = direction * (in.speed_m_s[f] - in.speed_m_s[r]);
    const double u = CorrectSide(side, e, lead, diff, dt_s);
    status->correction_side_m_s[side] = u;
    // Symmetric lead: the faster pair keeps the lead speed, the other is slowed.
    const double new_diff = diff - u;
    const double vf = new_diff >= 0.0 ? lead : lead + new_diff;
    const double vr = new_diff >= 0.0 ? lead - new_diff : lead;
    out.speed_m_s[f] = direction * vf;
    out.speed_m_s[r] = direction * vr;
    correction_sum += (out.speed_m_s[f] - in.speed_m_s[f]) + (out.speed_m_s[r] - in.speed_m_s[r]);
    if (new_diff < 0.0) ++rear_leads;
    active = active || u != 0.0;
  }
  status->torque_diff_nm = 0.5 * diff_sum;
  status->correction_m_s = 0.5 * correction_sum;
  status->leader = rear_leads == 2 ? 1 : 0;
  status->active = active;
  return out;
}

}  // namespace occ::feedback
