#include "drivetrain/drivetrain_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "common/motor_status.h"
#include "common/tick_clock.h"
#include "drivetrain/drivetrain_lcm.h"

namespace occ::drivetrain {

namespace {

TickJoinOptions JoinOptions(const DrivetrainConfig& config) {
  TickJoinOptions o;
  o.wait_s = config.setpoint_sync_wait_s;
  o.lag = 1;  // tick k waits for the set-point of the tick before
  o.queue_ticks = true;
  return o;
}

}  // namespace

DrivetrainNode::DrivetrainNode(lcm::LCM& lcm, const DrivetrainConfig& config,
                               const DrivetrainModel& model, const std::string& setpoint_channel,
                               int queue_capacity)
    : lcm_(lcm),
      manager_(config, model),
      setpoint_channel_(setpoint_channel),
      join_(
          JoinOptions(config), [this](const occ::motor_state_t& m) { HandleTick(m); },
          [this](int64_t seq, Missing why) {
            ++counters_.dropped;
            spdlog::warn("drivetrain: tick {} handled without the set-point of tick {} ({})", seq,
                         last_tick_seq_, ToString(why));
          }) {
  // Ready once configured and subscribed (the tick source may wait for it); holding
  // until set-points arrive.
  counters_.ready = true;
  counters_.state = "hold (waiting for ticks)";
  Subscribe<occ::motor_state_t>(lcm_, channel::kMotorState, queue_capacity,
                                [this](const occ::motor_state_t& m) {
                                  ++counters_.received;
                                  join_.AddTick(m, m.seq, MonotonicUs());
                                });
  Subscribe<occ::wheel_speeds_t>(
      lcm_, setpoint_channel_, queue_capacity, [this](const occ::wheel_speeds_t& m) {
        ++counters_.received;
        join_.AddInput(
            m.seq, true, [this, m] { HandleSetpoint(m); }, MonotonicUs());
      });
}

void DrivetrainNode::HandleTick(const occ::motor_state_t& msg) {
  const int64_t t0 = MonotonicUs();
  if (last_tick_seq_ >= 0 && msg.seq > last_tick_seq_ + 1) {
    counters_.dropped += msg.seq - last_tick_seq_ - 1;  // ticks lost before they came here
  }
  last_tick_seq_ = msg.seq;
  const int64_t newest_utime = manager_.newest_tick_utime();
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
    const occ::motor_cmd_t cmd = ToLcm(*r.hold_command);
    lcm_.publish(channel::kMotorCmd, &cmd);
  }
  if (r.setpoint_stale) ++counters_.stale;
  if (r.new_epoch) {
    LogNewEpoch(msg, newest_utime);
  } else {
    LogHold(r.event, r.setpoint_age_s, msg.seq);
  }
  LogDriveHold(r, msg);
  UpdateState();
  counters_.last_seq = msg.seq;
  counters_.RecordStep(static_cast<double>(MonotonicUs() - t0));
}

void DrivetrainNode::HandleSetpoint(const occ::wheel_speeds_t& msg) {
  const SetpointResult r = manager_.OnSetpoint(FromLcm(msg));
  if (r.drives_held) return;  // the tick's hold command stands; the hold is logged
  if (!r.command) {
    if (r.stale) {
      ++counters_.stale;
    } else {
      ++counters_.rejected;
    }
    int64_t suppressed = 0;
    if (reject_log_.Allow(&suppressed)) {
      spdlog::warn("drivetrain: set-point seq {} on {} ignored: {} ({} more suppressed)", msg.seq,
                   setpoint_channel_, RefusalReason(r), suppressed);
    }
    return;
  }
  const occ::motor_cmd_t cmd = ToLcm(*r.command);
  lcm_.publish(channel::kMotorCmd, &cmd);
  LogHold(r.event, 0.0, msg.seq);
  UpdateState();
}

std::string DrivetrainNode::RefusalReason(const SetpointResult& r) const {
  if (r.stale) return "stale";
  if (r.future) {
    return "more than " + std::to_string(kMaxFutureUs / 1000) + " ms ahead of the newest tick (" +
           std::to_string(manager_.newest_tick_utime()) + " us)";
  }
  return "non-finite or out-of-order";
}

void DrivetrainNode::UpdateState() {
  if (manager_.drives_held()) {
    counters_.state = "hold (drive not usable)";
  } else {
    counters_.state = manager_.holding() ? "hold" : "running";
  }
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

void DrivetrainNode::LogNewEpoch(const occ::motor_state_t& msg, int64_t newest_utime) {
  ++new_epochs_;
  int64_t suppressed = 0;
  if (!epoch_log_.Allow(&suppressed)) return;
  spdlog::warn(
      "drivetrain: tick {} at {} us is more than {} ms behind the newest tick ({} us): the tick "
      "source restarted, or that tick was forged. New epoch: set-points of the old one "
      "forgotten, holding until a set-point comes ({} more suppressed)",
      msg.seq, msg.utime, kMaxFutureUs / 1000, newest_utime, suppressed);
}

void DrivetrainNode::LogDriveHold(const TickResult& r, const occ::motor_state_t& msg) {
  if (r.drive_event == HoldEvent::kEntered) {
    ++drive_holds_;
    std::string drives;
    for (int i = 0; i < kNumWheels; ++i) {
      if (!(r.unusable_drives & (1u << i))) continue;
      char bits[16];
      std::snprintf(bits, sizeof bits, "0x%03x", static_cast<unsigned>(msg.status[i]));
      drives += std::string(drives.empty() ? "" : ", ") + WheelName(i) + " (status " + bits + ": " +
                motor_status::UnusableReasons(msg.status[i]) + ")";
    }
    spdlog::warn(
        "drivetrain: HOLD at tick {}: drive {} not usable: commanding zero speed to all four "
        "until all are usable",
        msg.seq, drives);
  } else if (r.drive_event == HoldEvent::kLeft) {
    spdlog::info(
        "drivetrain: drive hold released at tick {}: all four drives usable, driving "
        "resumes from rest",
        msg.seq);
  }
}

}  // namespace occ::drivetrain
