// Wiring of feedforward to LCM: the plan (--input), OCC_WHEEL_STATE and OCC_OBSTACLE in;
// set-points (--output) and OCC_FF_STATUS out, one each when a plan arrives, carrying
// the plan's seq/utime. dt comes from plan utimes; handlers never throw (STYLE.md 6).
// A plan is combined with the wheel state of its own tick and with the announcements
// made up to its tick (common/tick_buffer.h), never with whatever arrived last; a plan
// that overtakes its tick's wheel state waits for it (until the next plan). So the node's
// output does not depend on arrival timing (replays are identical).
#pragma once

#include <lcm/lcm-cpp.hpp>
#include <optional>
#include <string>

#include "common/node.h"
#include "common/tick_buffer.h"
#include "feedforward/feedforward_controller.h"
#include "occ/obstacle_t.hpp"
#include "occ/wheel_speeds_t.hpp"
#include "occ/wheel_state_t.hpp"

namespace occ::ff {

class FeedforwardNode {
 public:
  // Subscribes on `lcm`; `lcm` must outlive the node. `queue_capacity`: of each
  // subscription (common/node.h kControlQueue; deeper in a replay).
  FeedforwardNode(lcm::LCM& lcm, const FeedforwardConfig& config, std::string input_channel,
                  std::string output_channel, int queue_capacity = kControlQueue);
  FeedforwardNode(const FeedforwardNode&) = delete;
  FeedforwardNode& operator=(const FeedforwardNode&) = delete;

  const HealthCounters& counters() const { return counters_; }

 private:
  void OnPlan(const occ::wheel_speeds_t& msg);
  void Process(const occ::wheel_speeds_t& msg);
  void OnWheelState(const occ::wheel_state_t& msg);
  void OnObstacle(const occ::obstacle_t& msg);
  void Announce(const occ::obstacle_t& msg);
  void Warn(Throttle& throttle, const std::string& text);

  lcm::LCM& lcm_;
  FeedforwardController controller_;
  std::string output_channel_;
  HealthCounters counters_;
  TickBuffer<occ::wheel_state_t> states_;     // by tick seq
  TickBuffer<occ::obstacle_t> obstacles_{8};  // by tick utime of the announcement
  int64_t newest_state_seq_ = -1;
  std::optional<occ::wheel_speeds_t> pending_plan_;  // waits for its tick's wheel state
  std::optional<WheelState> state_;
  int64_t state_utime_ = -1;
  int64_t last_plan_utime_ = -1;
  std::string last_phase_ = "idle";
  Throttle obstacle_log_;
  Throttle plan_log_;
  Throttle state_log_;
};

}  // namespace occ::ff
