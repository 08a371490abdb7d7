#include "drivetrain/drivetrain_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "drivetrain/drivetrain_lcm.h"

namespace occ::drivetrain {

DrivetrainNode::DrivetrainNode(lcm::LCM& lcm, const DrivetrainConfig& config,
                               const DrivetrainModel& model, const std::string& setpoint_channel,
                               int queue_capacity)
    : lcm_(lcm), manager_(config, model), setpoint_channel_(setpoint_channel) {
  // Ready once configured and subscribed (the tick source may wait for it); holding
  // until set-points arrive.
  counters_.ready = true;
  counters_.state = "hold (waiting for ticks)";
  sync_ = config.setpoint_sync_wait_s > 0.0;
  Subscribe<occ::motor_state_t>(lcm_, channel::kMotorState, queue_capacity,
                                [this](const occ::motor_state_t& m) { OnMotorState(m); });
  Subscribe<occ::wheel_speeds_t>(lcm_, setpoint_channel_, queue_capacity,
                                 [this](const occ::wheel_speeds_t& m) { OnSetpoint(m); });
}

void DrivetrainNode::OnMotorState(const occ::motor_state_t& msg) {
  ++counters_.received;
  if (waiting_.empty() && ReadyForTick()) {
    HandleTick(msg);
    return;
  }
  if (waiting_.empty()) {
    waiting_deadline_us_ =
        MonotonicUs() + static_cast<int64_t>(1e6 * manager_.config().setpoint_sync_wait_s);
  }
  waiting_.push_back(msg);
}

bool DrivetrainNode::ReadyForTick() const {
  return !sync_ || last_tick_seq_ < 0 || last_setpoint_seq_ >= last_tick_seq_;
}

void DrivetrainNode::HandleReadyTicks() {
  while (!waiting_.empty() && ReadyForTick()) {
    const occ::motor_state_t tick = waiting_.front();
    waiting_.pop_front();
    HandleTick(tick);
    waiting_deadline_us_ =
        MonotonicUs() + static_cast<int64_t>(1e6 * manager_.config().setpoint_sync_wait_s);
  }
}

void DrivetrainNode::OnWall(int64_t now_us) {
  if (waiting_.empty() || now_us < waiting_deadline_us_) return;
  spdlog::warn(
      "drivetrain: no set-point for tick {} within {} ms: handling tick {} and no longer "
      "waiting for set-points",
      last_tick_seq_, 1e3 * manager_.config().setpoint_sync_wait_s, waiting_.front().seq);
  sync_ = false;
  ++counters_.dropped;
  HandleReadyTicks();
}

void DrivetrainNode::HandleTick(const occ::motor_state_t& msg) {
  const int64_t t0 = MonotonicUs();
  if (last_tick_seq_ >= 0 && msg.seq > last_tick_seq_ + 1) {
    counters_.dropped += msg.seq - last_tick_seq_ - 1;
  }
  last_tick_seq_ = msg.seq;
  const TickResult r = manager_.OnMotorState(FromLcm(msg));
  const occ::wheel_state_t wheel = ToLcm(r.wheel);
  lcm_.publish(channel::kWheelState, &wheel);
  if (r.invalid_wheels > 0) {
    counters_.rejected += r.invalid_wheels;
    int64_t suppressed = 0;
    if (invalid_log_.Allow(&suppressed)) {
      spdlog::warn(
          "drivetrain: tick {}: {} motor(s) faulted or non-finite -> valid=false"
          " ({} more suppressed)",
          msg.seq, r.invalid_wheels, suppressed);
    }
  }
  if (r.hold_command) {
    ++counters_.stale;
    const occ::motor_cmd_t cmd = ToLcm(*r.hold_command);
    lcm_.publish(channel::kMotorCmd, &cmd);
  }
  LogHold(r.event, r.setpoint_age_s, msg.seq);
  counters_.state = manager_.holding() ? "hold" : "running";
  counters_.last_seq = msg.seq;
  counters_.RecordStep(static_cast<double>(MonotonicUs() - t0));
}

void DrivetrainNode::OnSetpoint(const occ::wheel_speeds_t& msg) {
  ++counters_.received;
  HandleSetpoint(msg);
  last_setpoint_seq_ = std::max(last_setpoint_seq_, msg.seq);
  if (!sync_ && manager_.config().setpoint_sync_wait_s > 0.0 && msg.seq >= last_tick_seq_) {
    sync_ = true;  // the set-points have caught up with the ticks again
  }
  HandleReadyTicks();
}

void DrivetrainNode::HandleSetpoint(const occ::wheel_speeds_t& msg) {
  const SetpointResult r = manager_.OnSetpoint(FromLcm(msg));
  if (!r.command) {
    if (r.stale) {
      ++counters_.stale;
    } else {
      ++counters_.rejected;
    }
    int64_t suppressed = 0;
    if (reject_log_.Allow(&suppressed)) {
      spdlog::warn("drivetrain: {} set-point seq {} on {} ignored ({} more suppressed)",
                   r.stale ? "stale" : "non-finite or out-of-order", msg.seq, setpoint_channel_,
                   suppressed);
    }
    return;
  }
  const occ::motor_cmd_t cmd = ToLcm(*r.command);
  lcm_.publish(channel::kMotorCmd, &cmd);
  LogHold(r.event, 0.0, msg.seq);
  counters_.state = manager_.holding() ? "hold" : "running";
}

void DrivetrainNode::LogHold(HoldEvent event, double age_s, int64_t seq) {
  if (event == HoldEvent::kEntered) {
    spdlog::warn(
        "drivetrain: HOLD at tick {}: newest set-point on {} is {:.1f} ms old "
        "(timeout {:.1f} ms): commanding zero speed",
        seq, setpoint_channel_, 1e3 * age_s, 1e3 * manager_.config().setpoint_timeout_s);
  } else if (event == HoldEvent::kLeft) {
    spdlog::info("drivetrain: hold released by set-point seq {} on {}", seq, setpoint_channel_);
  }
}

}  // namespace occ::drivetrain
