#include "feedforward/feedforward_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "feedforward/feedforward_lcm.h"

namespace occ::ff {

namespace {

TickJoinOptions JoinOptions() {
  TickJoinOptions o;
  o.wait_s = -1.0;  // a plan waits for its wheel state until the next plan
  o.max_held = 32;
  return o;
}

}  // namespace

FeedforwardNode::FeedforwardNode(lcm::LCM& lcm, const FeedforwardConfig& config,
                                 std::string input_channel, std::string output_channel,
                                 int queue_capacity)
    : lcm_(lcm),
      controller_(config),
      output_channel_(std::move(output_channel)),
      join_(JoinOptions(), [this](const occ::wheel_speeds_t& plan) { Process(plan); }) {
  Subscribe<occ::wheel_speeds_t>(lcm_, input_channel, queue_capacity,
                                 [this](const occ::wheel_speeds_t& m) {
                                   ++counters_.received;
                                   join_.AddTick(m, m.seq, MonotonicUs());
                                 });
  Subscribe<occ::wheel_state_t>(
      lcm_, channel::kWheelState, queue_capacity, [this](const occ::wheel_state_t& m) {
        ++counters_.received;
        join_.AddInput(
            m.seq, true, [this, m] { controller_.OnWheelState(FromLcm(m)); }, MonotonicUs());
      });
  // Announcements are rare and must not be lost behind one another: a longer queue.
  Subscribe<occ::obstacle_t>(lcm_, channel::kObstacle, std::max(8, queue_capacity),
                             [this](const occ::obstacle_t& m) {
                               ++counters_.received;
                               join_.AddInput(
                                   m.tick_seq, false, [this, m] { Announce(m); }, MonotonicUs());
                             });
  counters_.ready = true;
  counters_.state = "idle";
}

void FeedforwardNode::Warn(Throttle& throttle, const std::string& text) {
  int64_t suppressed = 0;
  if (throttle.Allow(&suppressed)) {
    spdlog::warn("feedforward: {} ({} more suppressed)", text, suppressed);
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
  if (o.revises && o.kind == "cancel") {
    spdlog::info("feedforward: '{}' seq {} cancels seq {}: back to the plan over {} ms", o.source,
                 o.seq, o.revises_seq, 1e3 * controller_.config().smoothing_s);
  } else if (o.revises) {
    spdlog::info("feedforward: '{}' seq {} corrects seq {}: {} in {:.3f} m, direction {:+d}",
                 o.source, o.seq, o.revises_seq, FeedforwardController::SpecOf(o), o.distance_m,
                 o.direction);
  } else {
    spdlog::info("feedforward: obstacle {} from '{}' (seq {}) in {:.3f} m, direction {:+d}",
                 FeedforwardController::SpecOf(o), o.source, o.seq, o.distance_m, o.direction);
  }
}

void FeedforwardNode::Process(const occ::wheel_speeds_t& msg) {
  const int64_t t0 = MonotonicUs();
  const Output out = controller_.Step(FromLcm(msg));
  if (out.state_stale) {
    ++counters_.stale;
    Warn(state_log_, "no wheel state within " +
                         std::to_string(1e3 * controller_.config().stale_timeout_s) +
                         " ms of the plan: plan passes through");
  }
  if (out.plan_rejected) {
    ++counters_.rejected;
    Warn(plan_log_, "rejected plan #" + std::to_string(msg.seq) +
                        ": non-finite or beyond max_plan_speed_m_s: zero, disabled");
  }
  if (out.state_unusable && !out.state_stale) {
    ++counters_.rejected;
    Warn(state_log_, "wheel state invalid or non-finite: plan passes through");
  }
  const occ::wheel_speeds_t cmd = ToLcm(out.speeds, "feedforward");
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
