#include "planar_control/planar_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "common/tick_clock.h"
#include "planar_control/planar_lcm.h"

namespace occ::planar {

namespace {

TickJoinOptions JoinOptions(const PlanarConfig& config) {
  TickJoinOptions o;
  o.wait_s = config.teleop_sync_wait_s;
  o.synced_at_start = config.teleop_sync_from_start;
  o.max_held = 8192;  // commands ahead of their tick: seconds of a replay's lead at 500 Hz
  return o;
}

}  // namespace

PlanarNode::PlanarNode(lcm::LCM& lcm, const PlanarConfig& config, int queue_capacity)
    : lcm_(lcm),
      controller_(config),
      join_(
          JoinOptions(config), [this](const occ::wheel_state_t& tick) { Process(tick); },
          [this](int64_t seq, Missing why) {
            ++counters_.dropped;
            spdlog::warn("planar_control: tick {} planned without its teleop command ({})", seq,
                         ToString(why));
          }) {
  // Ready once configured and subscribed: the tick source (simulator, bridge) may wait
  // for every node's readiness before it starts ticking.
  counters_.ready = true;
  counters_.state = "waiting for ticks";
  Subscribe<occ::teleop_t>(lcm_, channel::kTeleop, queue_capacity,
                           [this](const occ::teleop_t& m) { OnTeleop(m); });
  Subscribe<occ::wheel_state_t>(lcm_, channel::kWheelState, queue_capacity,
                                [this](const occ::wheel_state_t& m) { OnWheelState(m); });
}

void PlanarNode::OnTeleop(const occ::teleop_t& msg) {
  ++counters_.received;
  join_.AddInput(
      msg.tick_seq, true, [this, msg] { TakeCommand(msg); }, MonotonicUs());
}

void PlanarNode::TakeCommand(const occ::teleop_t& msg) {
  const Offer offer = controller_.Take(FromLcm(msg), last_tick_utime_);
  if (offer == Offer::kTaken) return;
  ++counters_.rejected;
  int64_t suppressed = 0;
  if (offer == Offer::kOtherSource && reject_log_.Allow(&suppressed)) {
    spdlog::warn(
        "planar_control: refused teleop from '{}': '{}' has the robot until it is silent for "
        "{} s (a stop is always taken; {} more suppressed)",
        msg.source, controller_.source(), controller_.config().teleop_timeout_s, suppressed);
  } else if (offer == Offer::kInvalid && reject_log_.Allow(&suppressed)) {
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
  // A seq not newer than the last is a restarted tick source (the join starts a new
  // epoch), and so is a time more than kMaxFutureUs behind the newest (common/tick_clock.h:
  // the source restarted its clock, or the newest tick was forged far ahead); a newer seq
  // from a slightly older time is a broken one.
  const bool restarted = msg.seq <= last_tick_seq_ || StartsNewEpoch(msg.utime, last_tick_utime_);
  if (!restarted && msg.utime <= last_tick_utime_) {
    ++counters_.rejected;
    return;
  }
  if (msg.utime < last_tick_utime_) NewEpoch(msg);
  last_tick_seq_ = msg.seq;
  last_tick_utime_ = msg.utime;
  join_.AddTick(msg, msg.seq, MonotonicUs());
}

// Before the tick's own command is taken: it is stamped with the new epoch's time.
void PlanarNode::NewEpoch(const occ::wheel_state_t& msg) {
  ++new_epochs_;
  controller_.NewEpoch();
  int64_t suppressed = 0;
  if (epoch_log_.Allow(&suppressed)) {
    spdlog::warn(
        "planar_control: tick {} at {} us is behind the newest tick ({} us): the tick source "
        "restarted, or that tick was forged. New epoch: teleop command dropped, ramping to zero "
        "until one comes ({} more suppressed)",
        msg.seq, msg.utime, last_tick_utime_, suppressed);
  }
}

void PlanarNode::Process(const occ::wheel_state_t& msg) {
  const int64_t t0 = MonotonicUs();
  const PlanarOutput out = controller_.Step(msg.utime);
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
