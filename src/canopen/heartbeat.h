// Heartbeat producer and consumer (CiA 301 §7.2.8.3.2.2). Pure: times are passed in.
#pragma once

#include <cstdint>
#include <optional>

#include "canopen/codec.h"

namespace occ::canopen {

class HeartbeatProducer {
 public:
  HeartbeatProducer(uint8_t node, int64_t period_us) : node_(node), period_us_(period_us) {}
  void set_period_us(int64_t p) { period_us_ = p; }
  // The heartbeat to send now (state `state`), if the period has elapsed; period 0 = off.
  std::optional<CanFrame> Poll(int64_t now_us, NmtState state);

 private:
  uint8_t node_;
  int64_t period_us_;
  int64_t last_us_ = INT64_MIN / 2;
};

// Watches one producer. A producer counts as lost once `timeout_us` passed since its
// last heartbeat; a boot-up message (state 0) tells that the node restarted.
class HeartbeatConsumer {
 public:
  explicit HeartbeatConsumer(int64_t timeout_us = 0) : timeout_us_(timeout_us) {}
  void set_timeout_us(int64_t t) { timeout_us_ = t; }
  int64_t timeout_us() const { return timeout_us_; }
  void OnHeartbeat(int64_t now_us, NmtState state);
  // Forgets the producer (no timeout until the next heartbeat).
  void Reset() { seen_ = false; }
  bool seen() const { return seen_; }
  // True if a heartbeat was seen and the last one is older than the timeout.
  bool Lost(int64_t now_us) const {
    return timeout_us_ > 0 && seen_ && now_us - last_us_ > timeout_us_;
  }
  int64_t last_us() const { return last_us_; }
  NmtState state() const { return state_; }

 private:
  int64_t timeout_us_;
  bool seen_ = false;
  int64_t last_us_ = 0;
  NmtState state_ = NmtState::kBootUp;
};

}  // namespace occ::canopen
