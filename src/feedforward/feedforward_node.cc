#include "feedforward/feedforward_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "feedforward/feedforward_lcm.h"

namespace occ::ff {

FeedforwardNode::FeedforwardNode(lcm::LCM& lcm, const FeedforwardConfig& config,
                                 std::string input_channel, std::string output_channel,
                                 int queue_capacity)
    : lcm_(lcm), controller_(config), output_channel_(std::move(output_channel)) {
  Subscribe<occ::wheel_speeds_t>(lcm_, input_channel, queue_capacity,
                                 [this](const occ::wheel_speeds_t& m) { OnPlan(m); });
  Subscribe<occ::wheel_state_t>(lcm_, channel::kWheelState, queue_capacity,
                                [this](const occ::wheel_state_t& m) { OnWheelState(m); });
  // Announcements are rare and must not be lost behind one another: a longer queue.
  Subscribe<occ::obstacle_t>(lcm_, channel::kObstacle, std::max(8, queue_capacity),
                             [this](const occ::obstacle_t& m) { OnObstacle(m); });
  counters_.ready = true;
  counters_.state = "idle";
}

void FeedforwardNode::Warn(Throttle& throttle, const std::string& text) {
  int64_t suppressed = 0;
  if (throttle.Allow(&suppressed)) {
    spdlog::warn("feedforward: {} ({} more suppressed)", text, suppressed);
  }
}

void FeedforwardNode::OnWheelState(const occ::wheel_state_t& msg) {
  ++counters_.received;
  if (!states_.Push(msg.seq, msg)) {
    ++counters_.dropped;
    return;
  }
  newest_state_seq_ = msg.seq;
  if (pending_plan_ && msg.seq >= pending_plan_->seq) {
    const occ::wheel_speeds_t plan = *pending_plan_;
    pending_plan_.reset();
    Process(plan);
  }
}

void FeedforwardNode::OnObstacle(const occ::obstacle_t& msg) {
  ++counters_.received;
  if (!obstacles_.Push(msg.utime, msg)) {
    ++counters_.rejected;
    Warn(obstacle_log_, "rejected obstacle #" + std::to_string(msg.seq) +
                            ": not newer than the previous announcement");
  }
}

void FeedforwardNode::Announce(const occ::obstacle_t& msg) {
  const Obstacle o = FromLcm(msg);
  const std::string reason = controller_.Announce(o);
  if (!reason.empty()) {
    ++counters_.rejected;
    Warn(obstacle_log_, "rejected obstacle #" + std::to_string(msg.seq) + " from '" + msg.source +
                            "' (" + msg.kind + "): " + reason);
    return;
  }
  spdlog::info("feedforward: obstacle {} from '{}' in {:.3f} m, direction {:+d}",
               FeedforwardController::SpecOf(o), o.source, o.distance_m, o.direction);
}

void FeedforwardNode::OnPlan(const occ::wheel_speeds_t& msg) {
  ++counters_.received;
  if (pending_plan_) {  // its wheel state never came: plan it with what there is
    const occ::wheel_speeds_t plan = *pending_plan_;
    pending_plan_.reset();
    Process(plan);
  }
  if (newest_state_seq_ < msg.seq) {
    pending_plan_ = msg;
    return;
  }
  Process(msg);
}

void FeedforwardNode::Process(const occ::wheel_speeds_t& msg) {
  const int64_t t0 = MonotonicUs();
  const double dt_s = last_plan_utime_ < 0 || msg.utime <= last_plan_utime_
                          ? 0.0
                          : 1e-6 * (msg.utime - last_plan_utime_);
  last_plan_utime_ = msg.utime;
  states_.TakeUpTo(msg.seq, [this](const occ::wheel_state_t& m) {
    state_ = FromLcm(m);
    state_utime_ = m.utime;
  });
  obstacles_.TakeUpTo(msg.utime, [this](const occ::obstacle_t& m) { Announce(m); });
  const WheelState* state = nullptr;
  const double stale_us = 1e6 * controller_.config().stale_timeout_s;
  if (state_ && static_cast<double>(msg.utime - state_utime_) <= stale_us) {
    state = &*state_;
  } else if (controller_.active()) {
    ++counters_.stale;
    Warn(state_log_, "no wheel state within " + std::to_string(stale_us * 1e-3) +
                         " ms of the plan: plan passes through");
  }
  const Output out = controller_.Step(FromLcm(msg), state, dt_s);
  if (out.plan_rejected) {
    ++counters_.rejected;
    Warn(plan_log_, "rejected plan #" + std::to_string(msg.seq) +
                        ": non-finite or beyond max_plan_speed_m_s: zero, disabled");
  }
  if (out.state_unusable && state != nullptr) {
    ++counters_.rejected;
    Warn(state_log_, "wheel state invalid or non-finite: plan passes through");
  }
  const occ::wheel_speeds_t cmd = ToLcm(out.speeds, msg.seq, msg.utime);
  lcm_.publish(output_channel_, &cmd);
  const occ::feedforward_status_t status = ToLcm(out.status, msg.seq, msg.utime);
  lcm_.publish(channel::kFfStatus, &status);
  if (out.status.phase != last_phase_) {
    spdlog::info("feedforward: {} -> {}", last_phase_, out.status.phase);
    last_phase_ = out.status.phase;
  }
  counters_.state = out.status.phase;
  counters_.last_seq = msg.seq;
  counters_.RecordStep(static_cast<double>(MonotonicUs() - t0));
}

}  // namespace occ::ff
