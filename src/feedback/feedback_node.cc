#include "feedback/feedback_node.h"

#include <spdlog/spdlog.h>

#include "feedback/feedback_lcm.h"

namespace occ::feedback {

namespace {

TickJoinOptions JoinOptions() {
  TickJoinOptions o;
  o.wait_s = -1.0;  // set-points wait for their wheel state until the next set-points
  o.max_held = 32;
  return o;
}

}  // namespace

FeedbackNode::FeedbackNode(lcm::LCM& lcm, const Config& config, std::string input_channel,
                           std::string output_channel, int queue_capacity)
    : lcm_(lcm),
      mode_(config.mode),
      controller_(config),
      output_channel_(std::move(output_channel)),
      join_(JoinOptions(), [this](const occ::wheel_speeds_t& m) { Process(m); }) {
  Subscribe<occ::wheel_state_t>(lcm_, channel::kWheelState, queue_capacity,
                                [this](const occ::wheel_state_t& m) {
                                  ++counters_.received;
                                  join_.AddInput(
                                      m.seq, true, [this, m] { Feed(m); }, MonotonicUs());
                                });
  Subscribe<occ::wheel_speeds_t>(lcm_, input_channel, queue_capacity,
                                 [this](const occ::wheel_speeds_t& m) {
                                   ++counters_.received;
                                   join_.AddTick(m, m.seq, MonotonicUs());
                                 });
  counters_.ready = true;
  counters_.state = "running";
}

void FeedbackNode::Feed(const occ::wheel_state_t& m) {
  if (controller_.OnWheelState(FromLcm(m))) return;
  ++counters_.rejected;
  int64_t n = 0;
  if (reject_log_.Allow(&n)) {
    spdlog::warn("feedback: rejected wheel state seq {}: non-finite torque or speed ({} more)",
                 m.seq, n);
  }
}

void FeedbackNode::Process(const occ::wheel_speeds_t& m) {
  const int64_t t0 = MonotonicUs();
  Status status;
  const WheelSetpoints in = FromLcm(m);
  const occ::wheel_speeds_t out = ToLcm(controller_.Step(in, &status), "feedback");
  lcm_.publish(output_channel_, &out);
  const occ::feedback_status_t st = ToLcm(status, in, mode_);
  lcm_.publish(channel::kFbStatus, &st);
  if (status.reason == "stale" || status.reason == "non-finite") {
    ++counters_.stale;
    int64_t n = 0;
    if (stale_log_.Allow(&n)) {
      spdlog::warn("feedback: seq {}: {} input, set-points passed through ({} more)", m.seq,
                   status.reason, n);
    }
  }
  counters_.last_seq = m.seq;
  counters_.RecordStep(static_cast<double>(MonotonicUs() - t0));
}

}  // namespace occ::feedback
