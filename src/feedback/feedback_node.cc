#include "feedback/feedback_node.h"

#include <spdlog/spdlog.h>

#include "feedback/feedback_lcm.h"

namespace occ::feedback {

FeedbackNode::FeedbackNode(lcm::LCM& lcm, const Config& config, std::string input_channel,
                           std::string output_channel, int queue_capacity)
    : lcm_(lcm),
      mode_(config.mode),
      controller_(config),
      output_channel_(std::move(output_channel)) {
  Subscribe<occ::wheel_state_t>(lcm_, channel::kWheelState, queue_capacity,
                                [this](const occ::wheel_state_t& m) { OnWheelState(m); });
  Subscribe<occ::wheel_speeds_t>(lcm_, input_channel, queue_capacity,
                                 [this](const occ::wheel_speeds_t& m) { OnSetpoint(m); });
  counters_.ready = true;
  counters_.state = "running";
}

void FeedbackNode::OnWheelState(const occ::wheel_state_t& msg) {
  ++counters_.received;
  if (!states_.Push(msg.seq, msg)) {
    ++counters_.dropped;
    return;
  }
  newest_state_seq_ = msg.seq;
  if (pending_ && msg.seq >= pending_->seq) ReleasePending();
}

void FeedbackNode::OnSetpoint(const occ::wheel_speeds_t& msg) {
  ++counters_.received;
  ReleasePending();
  if (newest_state_seq_ < msg.seq) {
    pending_ = msg;
    return;
  }
  Process(msg);
}

void FeedbackNode::ReleasePending() {
  if (!pending_) return;
  const occ::wheel_speeds_t m = *pending_;
  pending_.reset();
  Process(m);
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
  states_.TakeUpTo(m.seq, [this](const occ::wheel_state_t& s) { Feed(s); });
  Status status;
  const Speeds in = FromLcm(m);
  const occ::wheel_speeds_t out = ToLcm(controller_.Step(in, &status));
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
