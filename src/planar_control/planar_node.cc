#include "planar_control/planar_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "planar_control/planar_lcm.h"

namespace occ::planar {

PlanarNode::PlanarNode(lcm::LCM& lcm, const PlanarConfig& config, int queue_capacity)
    : lcm_(lcm), controller_(config) {
  // Ready once configured and subscribed: the tick source (simulator, bridge) may wait
  // for every node's readiness before it starts ticking.
  counters_.ready = true;
  counters_.state = "waiting for ticks";
  teleop_tick_locked_ = config.teleop_sync_from_start;
  Subscribe<occ::teleop_t>(lcm_, channel::kTeleop, queue_capacity,
                           [this](const occ::teleop_t& m) { OnTeleop(m); });
  Subscribe<occ::wheel_state_t>(lcm_, channel::kWheelState, queue_capacity,
                                [this](const occ::wheel_state_t& m) { OnWheelState(m); });
}

void PlanarNode::OnTeleop(const occ::teleop_t& msg) {
  ++counters_.received;
  // Held for its tick unless a tick waits: then the teleop has answered a later tick than
  // the waiting one, whose command is not coming, and this one releases it.
  const bool before_its_tick = teleop_tick_locked_ && !pending_ && msg.utime > last_tick_utime_ &&
                               msg.utime - last_tick_utime_ <= kMaxCommandLeadUs;
  if (before_its_tick && early_commands_.Push(msg.utime, msg)) return;
  TakeEarlyCommands(INT64_MAX);  // taken on arrival: any held ones first, in order
  TakeCommand(msg);
}

void PlanarNode::TakeEarlyCommands(int64_t up_to_utime) {
  early_commands_.TakeUpTo(up_to_utime, [this](const occ::teleop_t& m) { TakeCommand(m); });
}

void PlanarNode::TakeCommand(const occ::teleop_t& msg) {
  const bool accepted = controller_.SetCommand(FromLcm(msg), last_tick_utime_);
  teleop_stamp_ = msg.utime;
  teleop_tick_locked_ = IsRecentTick(msg.utime);
  if (pending_ && msg.utime >= pending_->utime) {
    const occ::wheel_state_t tick = *pending_;
    pending_.reset();
    Process(tick);
  }
  if (accepted) return;
  ++counters_.rejected;
  int64_t suppressed = 0;
  if (reject_log_.Allow(&suppressed)) {
    spdlog::warn(
        "planar_control: rejected teleop from '{}' (v={} m/s, omega={} rad/s): "
        "non-finite or beyond max_linear_speed_m_s={} / max_angular_speed_rad_s={}"
        " ({} more suppressed)",
        msg.source, msg.linear_speed_m_s, msg.angular_speed_rad_s,
        controller_.config().max_linear_speed_m_s, controller_.config().max_angular_speed_rad_s,
        suppressed);
  }
}

void PlanarNode::OnWheelState(const occ::wheel_state_t& msg) {
  ++counters_.received;
  if (last_tick_utime_ >= 0 && msg.utime <= last_tick_utime_) {
    ++counters_.rejected;  // out of order or repeated tick
    return;
  }
  last_tick_utime_ = msg.utime;
  recent_ticks_[recent_next_] = msg.utime;
  recent_next_ = (recent_next_ + 1) % recent_ticks_.size();
  if (pending_) {  // a newer tick while waiting (not lockstep): plan the old one now
    const occ::wheel_state_t tick = *pending_;
    pending_.reset();
    ++counters_.dropped;
    Process(tick);
  }
  TakeEarlyCommands(msg.utime);  // commands that came before this tick, as if after it
  const bool wait = teleop_tick_locked_ && controller_.config().teleop_sync_wait_s > 0.0 &&
                    teleop_stamp_ < msg.utime;
  if (!wait) {
    Process(msg);
    return;
  }
  pending_ = msg;
  pending_deadline_us_ =
      MonotonicUs() + static_cast<int64_t>(1e6 * controller_.config().teleop_sync_wait_s);
}

bool PlanarNode::IsRecentTick(int64_t utime) const {
  if (last_tick_utime_ < 0) return false;
  for (int64_t t : recent_ticks_) {
    if (t == utime) return true;
  }
  return false;
}

void PlanarNode::OnWall(int64_t now_us) {
  if (!pending_ || now_us < pending_deadline_us_) return;
  spdlog::warn(
      "planar_control: no teleop command for tick {} within {} ms: planning with the newest "
      "one and no longer waiting for the teleop",
      pending_->seq, 1e3 * controller_.config().teleop_sync_wait_s);
  teleop_tick_locked_ = false;
  ++counters_.dropped;
  const occ::wheel_state_t tick = *pending_;
  pending_.reset();
  Process(tick);
  TakeEarlyCommands(INT64_MAX);  // no longer tick-locked: nothing is held for its tick
}

void PlanarNode::Process(const occ::wheel_state_t& msg) {
  const int64_t t0 = MonotonicUs();
  const double dt_s = processed_tick_utime_ < 0
                          ? 0.0
                          : static_cast<double>(msg.utime - processed_tick_utime_) / 1e6;
  processed_tick_utime_ = msg.utime;
  const PlanarOutput out = controller_.Step(msg.utime, dt_s);
  const occ::wheel_speeds_t plan = ToLcm(out, msg.seq, msg.utime);
  lcm_.publish(channel::kWheelPlan, &plan);
  if (out.state == CommandState::kStale) ++counters_.stale;
  LogState(out);
  counters_.state = ToString(out.state);
  counters_.last_seq = msg.seq;
  counters_.RecordStep(static_cast<double>(MonotonicUs() - t0));
}

void PlanarNode::LogState(const PlanarOutput& out) {
  const CommandState state = out.state;
  const double timeout_s = controller_.config().teleop_timeout_s;
  int64_t suppressed = 0;
  if (state == CommandState::kGoingStale) {
    // Once, when the early stop ramp starts (throttled together with the stale warning).
    if (last_state_ != CommandState::kGoingStale && stale_log_.Allow(&suppressed)) {
      spdlog::warn(
          "planar_control: teleop command going stale: {:.3f} s old, stale at {} s (in "
          "{:.3f} s); ramping to zero from v={:.4f} m/s, omega={:.4f} rad/s, zero in {:.3f} s"
          " ({} more suppressed)",
          out.command_age_s, timeout_s, timeout_s - out.command_age_s, out.body.linear_m_s,
          out.body.angular_rad_s, out.stop_ramp_s, suppressed);
    }
  } else if (state == CommandState::kStale) {
    if (stale_log_.Allow(&suppressed)) {
      spdlog::warn(
          "planar_control: teleop command older than {} s: stale, ramping to zero ({} more "
          "suppressed)",
          timeout_s, suppressed);
    }
  } else if (state != last_state_) {
    spdlog::info("planar_control: {} -> {}", ToString(last_state_), ToString(state));
  }
  last_state_ = state;
}

}  // namespace occ::planar
