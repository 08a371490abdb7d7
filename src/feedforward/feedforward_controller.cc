#include "feedforward/feedforward_controller.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace occ::ff {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDefaultIThickness_m = 0.010;
// Below this planned speed a set-point is not normalised by its plan (handover).
constexpr double kMinPlan_m_s = 1e-9;

// Wheel indices (FL=0, FR=1, RR=2, RL=3) of the kinematic front and rear pair, per side
// (left, right), for a direction of travel.
struct Pairs {
  std::array<int, 2> front;
  std::array<int, 2> rear;
};
Pairs PairsFor(int direction) {
  return direction > 0 ? Pairs{{0, 1}, {3, 2}} : Pairs{{3, 2}, {0, 1}};
}

std::string Number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

bool Finite(const WheelSetpoints& s) {
  return std::all_of(s.speed_m_s.begin(), s.speed_m_s.end(),
                     [](double v) { return std::isfinite(v); });
}

bool Usable(const WheelState& s) {
  for (int i = 0; i < 4; ++i) {
    if (!s.valid[i] || !std::isfinite(s.angle_rad[i])) return false;
  }
  return true;
}

}  // namespace

const char* ToString(Mode mode) {
  switch (mode) {
    case Mode::kExact:
      return "exact";
    case Mode::kThesisTime:
      return "thesis-time";
    case Mode::kThesisTravel:
      return "thesis-travel";
  }
  return "?";
}

FeedforwardController::FeedforwardController(const FeedforwardConfig& config) : config_(config) {}

std::string FeedforwardController::SpecOf(const Obstacle& o) {
  if (o.kind == "concave" || o.kind == "convex") return o.kind + ":" + Number(o.gamma_deg);
  if (o.kind == "iprofile") {
    return "iprofile:" + Number((o.size_m > 0 ? o.size_m : kDefaultIThickness_m) * 1e3);
  }
  if (o.kind == "step") return "step:" + Number(o.size_m * 1e3);
  if (o.kind == "spec") return o.spec;
  return "";
}

std::string FeedforwardController::Validate(const Obstacle& o) const {
  const std::string& k = o.kind;
  if (k != "concave" && k != "convex" && k != "iprofile" && k != "step" && k != "spec") {
    return "unknown kind '" + k + "' (concave, convex, iprofile, step, spec)";
  }
  if (!std::isfinite(o.gamma_deg) || !std::isfinite(o.size_m) || !std::isfinite(o.distance_m)) {
    return "non-finite gamma_deg, size_m or distance_m";
  }
  if (!(o.distance_m >= 0.0 && o.distance_m <= config_.max_distance_m)) {
    return "distance_m = " + Number(o.distance_m) + " outside [0, " +
           Number(config_.max_distance_m) + "]";
  }
  if (o.direction != 1 && o.direction != -1) return "direction must be +1 or -1";
  if (k == "concave" && !(o.gamma_deg >= 90.0 && o.gamma_deg < 180.0)) {
    return "gamma_deg = " + Number(o.gamma_deg) + " outside [90, 180) for a concave edge";
  }
  if (k == "convex" && !(o.gamma_deg > 180.0 && o.gamma_deg <= 270.0)) {
    return "gamma_deg = " + Number(o.gamma_deg) + " outside (180, 270] for a convex edge";
  }
  if (k == "iprofile" && !(o.size_m >= 0.0 && o.size_m <= 0.5)) {
    return "size_m = " + Number(o.size_m) + " outside [0, 0.5] for an I-profile";
  }
  if (k == "step" && !(o.size_m != 0.0 && std::abs(o.size_m) <= 0.5)) {
    return "size_m = " + Number(o.size_m) + ": a step needs a height in [-0.5, 0.5] m, not 0";
  }
  if (k == "spec" && o.spec.empty()) return "kind 'spec' without a spec";
  if (o.spec.size() > kMaxSpecChars) {
    return "spec of " + std::to_string(o.spec.size()) + " characters, more than " +
           std::to_string(kMaxSpecChars);
  }
  if (config_.mode != Mode::kExact && k != "concave" && k != "convex" && k != "iprofile") {
    return std::string("mode ") + ToString(config_.mode) +
           " has formulas for concave, convex and iprofile only, not '" + k + "'";
  }
  return "";
}

std::string FeedforwardController::Prepare(const Obstacle& o, Crossing* x) const {
  std::string reason = Validate(o);
  if (!reason.empty()) return reason;
  x->obstacle = o;
  try {
    const kin::OffsetPath path(kin::ProfileFromSpec(SpecOf(o)), config_.wheel_radius_m);
    // The table is built here, inside the node's LCM handler: an announcement from the
    // network must not ask for an unbounded one (the table runs until the rear wheel is
    // 4 wheel distances past the profile's end, one row per table step).
    const double rows = (path.s_max_m() + 4 * config_.wheel_distance_m) / config_.table_step_m;
    if (!(rows <= static_cast<double>(config_.max_table_rows))) {
      return "profile of " + Number(path.s_max_m()) + " m needs " + Number(std::ceil(rows)) +
             " table rows, more than max_table_rows " + std::to_string(config_.max_table_rows);
    }
    x->table = kin::ConfigurationTable::Build(path, config_.wheel_distance_m, config_.table_step_m);
  } catch (const kin::ProfileError& e) {
    return e.what();
  }
  if (o.kind == "iprofile") {
    x->edge = kin::thesis::Edge::kIProfile;
    x->gamma_rad = 1.5 * kPi;
    x->thickness_m = o.size_m > 0 ? o.size_m : kDefaultIThickness_m;
  } else {
    x->edge = o.kind == "convex" ? kin::thesis::Edge::kConvex : kin::thesis::Edge::kConcave;
    x->gamma_rad = o.gamma_deg * kPi / 180.0;
  }
  return "";
}

std::string FeedforwardController::Check(const Obstacle& o) const {
  Crossing x;
  return Prepare(o, &x);
}

std::string FeedforwardController::Announce(const Obstacle& o) {
  if (o.revises) return o.kind == "cancel" ? Cancel(o) : Correct(o);
  if (o.kind == "cancel") return "kind 'cancel' without revises: it names no announcement";
  return AnnounceNew(o);
}

std::string FeedforwardController::AnnounceNew(const Obstacle& o) {
  if (crossing_) {
    return "an obstacle announced by '" + crossing_->obstacle.source + "' (seq " +
           std::to_string(crossing_->seqs.front()) +
           ") is still being crossed: correct or cancel it (revises)";
  }
  Crossing x;
  const std::string reason = Prepare(o, &x);
  if (!reason.empty()) return reason;
  x.seqs = {o.seq};
  if (handover_) {  // still returning from a cancel: go on from where the command is
    StartHandover(false);
    x.seed_blend = true;
  }
  crossing_ = std::move(x);
  return "";
}

bool FeedforwardController::Names(const Obstacle& o) const {
  return crossing_ && crossing_->obstacle.source == o.source &&
         std::find(crossing_->seqs.begin(), crossing_->seqs.end(), o.revises_seq) !=
             crossing_->seqs.end();
}

// "cancel of operator seq 7: no such active announcement (active: operator seq 5)".
std::string FeedforwardController::Unknown(const Obstacle& o, const char* what) const {
  std::string active = "none active";
  if (crossing_) {
    const std::vector<int64_t>& seqs = crossing_->seqs;
    active = "active: " + crossing_->obstacle.source + " seq " + std::to_string(seqs.front());
    for (size_t i = 1; i < seqs.size(); ++i) {
      active += (i == 1 ? ", corrected as seq " : ", ") + std::to_string(seqs[i]);
    }
  }
  return std::string(what) + " of " + o.source + " seq " + std::to_string(o.revises_seq) +
         ": no such active announcement (" + active + ")";
}

std::string FeedforwardController::Cancel(const Obstacle& o) {
  if (!Names(o)) return Unknown(o, "cancel");
  crossing_.reset();
  StartHandover(true);
  note_.clear();
  return "";
}

std::string FeedforwardController::Correct(const Obstacle& o) {
  if (!Names(o)) return Unknown(o, "correction");
  const Crossing& old = *crossing_;
  if (o.direction != old.obstacle.direction) {
    return "a correction keeps the direction (" + std::to_string(old.obstacle.direction) +
           "): cancel and announce anew";
  }
  Crossing x;
  const std::string reason = Prepare(o, &x);
  if (!reason.empty()) return reason;  // the old crossing goes on
  x.seqs = old.seqs;
  x.seqs.push_back(o.seq);
  if (old.armed || handover_) {  // its set-points were commanded: hand over from them
    StartHandover(false);
    x.seed_blend = true;
  }
  crossing_ = std::move(x);
  note_ = "corrected";
  return "";
}

void FeedforwardController::StartHandover(bool cancel) {
  Handover h;
  h.start = last_norm_;
  h.cancel = cancel;
  handover_ = h;
}

// The s_front whose table angle (front or rear column) equals psi, searched from the
// row of s_guess: O(1) per tick while the robot moves a few rows per tick. The leader's
// column increases along the table wherever it leads (its motor turns the faster).
double FeedforwardController::Invert(const kin::ConfigurationTable& t, bool front_column,
                                     double psi, double s_guess) const {
  const auto& rows = t.rows();
  auto col = [&](size_t i) {
    return front_column ? rows[i].motor_front_rad : rows[i].motor_rear_rad;
  };
  const size_t n = rows.size();
  const double r = config_.wheel_radius_m, h = t.step_m(), s0 = rows.front().s_front_m;
  if (n < 2 || psi <= col(0)) return s0 + (psi - col(0)) * r;  // straight before the table
  if (psi >= col(n - 1)) return rows.back().s_front_m + (psi - col(n - 1)) * r;
  const double x = std::clamp((s_guess - s0) / h, 0.0, static_cast<double>(n - 2));
  size_t i = static_cast<size_t>(x);
  while (i > 0 && col(i) > psi) --i;
  while (i + 2 < n && col(i + 1) < psi) ++i;
  const double d = col(i + 1) - col(i);
  const double w = d > 0.0 ? std::clamp((psi - col(i)) / d, 0.0, 1.0) : 0.0;
  return s0 + (static_cast<double>(i) + w) * h;
}

FeedforwardController::Track FeedforwardController::Locate(Crossing& x,
                                                           const WheelState& state) const {
  const Pairs p = PairsFor(x.obstacle.direction);
  const double sigma = x.obstacle.direction;
  Track tr;
  tr.psi_front = sigma * 0.5 * (state.angle_rad[p.front[0]] + state.angle_rad[p.front[1]]);
  tr.psi_rear = sigma * 0.5 * (state.angle_rad[p.rear[0]] + state.angle_rad[p.rear[1]]);
  if (!x.armed) {  // the leading wheel is distance_m before the edge now
    const double s0 = -x.obstacle.distance_m;
    const kin::Configuration c0 = x.table.At(s0);
    x.offset_front_rad = c0.motor_front_rad - tr.psi_front;
    x.offset_rear_rad = c0.motor_rear_rad - tr.psi_rear;
    x.s_front_m = s0;
    x.front_leads = true;
    x.start_psi_front = tr.psi_front;
    x.last_psi_front = tr.psi_front;
    x.last_psi_rear = tr.psi_rear;
    x.armed = true;
  }
  const double tf = tr.psi_front + x.offset_front_rad, tb = tr.psi_rear + x.offset_rear_rad;
  auto estimate = [&]() {
    x.s_front_m = Invert(x.table, x.front_leads, x.front_leads ? tf : tb, x.s_front_m);
    tr.c = x.table.At(x.s_front_m);
  };
  estimate();
  // The faster motor leads. q_m < 0 (one motor turning backwards, e.g. over plates much
  // thinner than r) compares by magnitude too.
  const bool front_leads = std::abs(tr.c.q_motor) <= 1.0;
  if (front_leads != x.front_leads) {
    x.front_leads = front_leads;
    estimate();
  }
  const double r = config_.wheel_radius_m;
  tr.cam_error_m = x.front_leads ? (tb - tr.c.motor_rear_rad) * r : (tf - tr.c.motor_front_rad) * r;
  return tr;
}

// Keeps a normalised set-point continuous where the geometric target steps (a concave
// kink): the command starts at its last value and reaches the target linearly within
// smoothing_s; elsewhere the command is the target exactly.
std::array<double, 2> FeedforwardController::Blend(Crossing& x, std::array<double, 2> norm,
                                                   double dt_s) const {
  if (config_.smoothing_s <= 0.0) return norm;
  if (x.seed_blend) {  // the handover blends this tick's change
    x.last_norm = norm;
    x.seed_blend = false;
  }
  std::array<double, 2> cmd{};
  for (int k = 0; k < 2; ++k) {
    const double previous = x.last_norm[k] + x.blend[k];
    if (std::abs(norm[k] - x.last_norm[k]) > config_.step_threshold) {
      x.blend[k] = previous - norm[k];
      x.blend_rate[k] = std::abs(x.blend[k]) / config_.smoothing_s;
    }
    const double decay = x.blend_rate[k] * std::max(dt_s, 0.0);
    x.blend[k] =
        x.blend[k] > 0 ? std::max(0.0, x.blend[k] - decay) : std::min(0.0, x.blend[k] + decay);
    x.last_norm[k] = norm[k];
    cmd[k] = std::clamp(norm[k] + x.blend[k], -1.0, 1.0);
  }
  return cmd;
}

Output FeedforwardController::Exact(Crossing& x, const Track& tr, const WheelSetpoints& plan,
                                    double dt_s) {
  const Pairs p = PairsFor(x.obstacle.direction);
  const double sigma = x.obstacle.direction, q = tr.c.q_motor;
  std::array<double, 2> norm =
      x.front_leads ? std::array<double, 2>{1.0, q} : std::array<double, 2>{1.0 / q, 1.0};
  norm = Blend(x, norm, dt_s);
  Output out;
  out.speeds = plan;
  for (int j = 0; j < 2; ++j) {
    const int lead = x.front_leads ? p.front[j] : p.rear[j];
    const double v = sigma * plan.speed_m_s[lead];
    double kin_front = norm[0] * v, kin_rear = norm[1] * v;
    // Electronic cam: slow a follower that is ahead of the profile, speed up one behind.
    const double bound = config_.cam_max_fraction * std::abs(v);
    const double corr = std::clamp(-config_.cam_gain_per_s * tr.cam_error_m, -bound, bound);
    double& follower = x.front_leads ? kin_rear : kin_front;
    follower = std::clamp(follower + corr, -std::abs(v), std::abs(v));  // never above the plan
    out.speeds.speed_m_s[p.front[j]] = sigma * kin_front;
    out.speeds.speed_m_s[p.rear[j]] = sigma * kin_rear;
  }
  FillStatus(x, tr, &out.status);
  out.status.phase = tr.c.s_front_m < 0.0 ? "approach" : "crossing";
  const double kin_ratio = norm[1] / norm[0];
  out.status.q_motor = sigma > 0 ? kin_ratio : 1.0 / kin_ratio;
  return out;
}

Output FeedforwardController::Thesis(Crossing& x, const Track& tr, const WheelSetpoints& plan,
                                     double dt_s) {
  const Pairs p = PairsFor(x.obstacle.direction);
  const double sigma = x.obstacle.direction, r = config_.wheel_radius_m;
  if (!x.thesis_started) {
    if ((tr.psi_front - x.start_psi_front) * r < x.obstacle.distance_m) {
      Output out = PassThrough(plan, "approach");
      FillStatus(x, tr, &out.status);
      out.status.phase = "approach";
      return out;
    }
    x.thesis_started = true;  // thesis' start(): t = 0 at the edge, v = obstacle_vel
    x.thesis_v_m_s = 0.5 * std::abs(plan.speed_m_s[p.front[0]] + plan.speed_m_s[p.front[1]]);
    x.thesis_front_leads = true;
    x.last_psi_front = tr.psi_front;
    x.last_psi_rear = tr.psi_rear;
  }
  if (config_.mode == Mode::kThesisTime) {
    x.thesis_x_m = x.thesis_v_m_s * x.thesis_t_s;  // v_x * t, then t += dt (App. C.1)
    x.thesis_t_s += std::max(dt_s, 0.0);
  } else {  // leading-wheel revolutions: n * 2 pi r
    x.thesis_x_m +=
        (x.thesis_front_leads ? tr.psi_front - x.last_psi_front : tr.psi_rear - x.last_psi_rear) *
        r;
  }
  x.last_psi_front = tr.psi_front;
  x.last_psi_rear = tr.psi_rear;
  const kin::thesis::ScheduleStep step = kin::thesis::Schedule(
      x.edge, x.gamma_rad, x.thickness_m, config_.wheel_distance_m, r, x.thesis_x_m);
  if (step.done) {
    crossing_.reset();
    return PassThrough(plan, "idle");
  }
  double ratio = step.follower_ratio;
  if (!std::isfinite(ratio) || ratio > config_.thesis_max_ratio) ratio = config_.thesis_max_ratio;
  ratio = std::max(ratio, 0.0);
  x.thesis_front_leads = step.front_leads;
  Output out;
  out.speeds = plan;
  for (int j = 0; j < 2; ++j) {
    const int lead = step.front_leads ? p.front[j] : p.rear[j];
    const int follow = step.front_leads ? p.rear[j] : p.front[j];
    out.speeds.speed_m_s[follow] = ratio * plan.speed_m_s[lead];
  }
  FillStatus(x, tr, &out.status);
  out.status.phase = "phase " + std::to_string(step.phase);
  out.status.leader = (step.front_leads == (sigma > 0)) ? 0 : 1;
  const double kin_ratio = step.front_leads ? ratio : 1.0 / ratio;
  out.status.q_motor = sigma > 0 ? kin_ratio : 1.0 / kin_ratio;
  return out;
}

void FeedforwardController::FillStatus(const Crossing& x, const Track& tr, Status* s) const {
  const bool forward = x.obstacle.direction > 0;
  s->mode = ToString(config_.mode);
  s->active = true;
  s->leader = (x.front_leads == forward) ? 0 : 1;
  s->s_front_m = forward ? tr.c.s_front_m : tr.c.s_rear_m;
  s->s_rear_m = forward ? tr.c.s_rear_m : tr.c.s_front_m;
  s->q_motor_profile = forward ? tr.c.q_motor : 1.0 / tr.c.q_motor;
  s->cam_error_m = tr.cam_error_m;
}

Output FeedforwardController::PassThrough(const WheelSetpoints& plan,
                                          const std::string& phase) const {
  Output out;
  out.speeds = plan;
  out.status.mode = ToString(config_.mode);
  out.status.phase = phase;
  return out;
}

const WheelState* FeedforwardController::FreshState(int64_t plan_utime) const {
  const double stale_us = 1e6 * config_.stale_timeout_s;
  if (state_ && static_cast<double>(plan_utime - state_->utime) <= stale_us) return &*state_;
  return nullptr;
}

Output FeedforwardController::Step(const WheelSetpoints& plan) {
  const double dt_s = clock_.Advance(plan.utime);
  const WheelState* state = FreshState(plan.utime);
  const bool stale = state == nullptr && active();
  Output out = Step(plan, state, dt_s);
  out.state_stale = stale;
  out.speeds.utime = plan.utime;
  out.speeds.seq = plan.seq;
  return out;
}

Output FeedforwardController::Step(const WheelSetpoints& plan, const WheelState* state,
                                   double dt_s) {
  const bool plan_ok =
      Finite(plan) && std::all_of(plan.speed_m_s.begin(), plan.speed_m_s.end(), [&](double v) {
        return std::abs(v) <= config_.max_plan_speed_m_s;
      });
  if (!plan_ok) {
    Output out = PassThrough(WheelSetpoints{}, crossing_ ? "crossing" : "idle");
    out.status.active = crossing_.has_value();
    out.plan_rejected = true;
    return out;
  }
  Output out = Regime(plan, state, dt_s);
  ApplyHandover(plan, dt_s, &out);
  if (!note_.empty()) {
    out.status.phase = note_;
    note_.clear();
  }
  Remember(plan, out);
  return out;
}

// The output of the crossing (or pass-through) alone, before any handover.
Output FeedforwardController::Regime(const WheelSetpoints& plan, const WheelState* state,
                                     double dt_s) {
  if (!crossing_) return PassThrough(plan, handover_ && handover_->cancel ? "cancelled" : "idle");
  if (state == nullptr || !Usable(*state)) {
    Output out = PassThrough(plan, "crossing");
    out.status.active = true;
    out.state_unusable = true;
    return out;
  }
  Crossing& x = *crossing_;
  const Track tr = Locate(x, *state);
  if (tr.c.s_front_m < -x.obstacle.distance_m - config_.abort_backoff_m) {
    crossing_.reset();
    return PassThrough(plan, "aborted");
  }
  if (config_.mode != Mode::kExact) return Thesis(x, tr, plan, dt_s);
  if (x.s_front_m >= x.table.rows().back().s_front_m) {  // the trailing pair has passed
    crossing_.reset();
    return PassThrough(plan, "idle");
  }
  return Exact(x, tr, plan, dt_s);
}

// Moves each set-point from the last commanded one (normalised by its plan) to the
// target's linearly within smoothing_s; the first tick fixes the gap. A wheel whose plan
// is ~0 gets no offset (its set-point is ~0 either way).
void FeedforwardController::ApplyHandover(const WheelSetpoints& plan, double dt_s, Output* out) {
  if (!handover_) return;
  Handover& h = *handover_;
  const double smoothing = config_.smoothing_s;
  std::array<double, 4> norm{};
  bool done = true;
  for (int w = 0; w < 4; ++w) {
    const double p = plan.speed_m_s[w];
    double& v = out->speeds.speed_m_s[w];
    const bool scalable = std::abs(p) > kMinPlan_m_s;
    if (!h.started) {
      h.offset[w] = scalable && smoothing > 0.0 ? h.start[w] - v / p : 0.0;
      h.rate[w] = smoothing > 0.0 ? std::abs(h.offset[w]) / smoothing : 0.0;
    }
    const double decay = h.rate[w] * std::max(dt_s, 0.0);
    h.offset[w] =
        h.offset[w] > 0 ? std::max(0.0, h.offset[w] - decay) : std::min(0.0, h.offset[w] + decay);
    if (scalable) v = std::clamp(v / p + h.offset[w], -1.0, 1.0) * p;
    norm[w] = scalable ? v / p : 1.0;
    done = done && h.offset[w] == 0.0;
  }
  h.started = true;
  if (norm[0] != 0.0) out->status.q_motor = norm[3] / norm[0];  // physical RL / FL
  if (done) handover_.reset();
}

void FeedforwardController::Remember(const WheelSetpoints& plan, const Output& out) {
  for (int w = 0; w < 4; ++w) {
    const double p = plan.speed_m_s[w];
    if (std::abs(p) > kMinPlan_m_s) last_norm_[w] = out.speeds.speed_m_s[w] / p;
  }
}

}  // namespace occ::ff
