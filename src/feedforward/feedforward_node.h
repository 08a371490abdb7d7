// Wiring of feedforward to LCM: the plan (--input), OCC_WHEEL_STATE and OCC_OBSTACLE in;
// set-points (--output) and OCC_FF_STATUS out, one each when a plan arrives, carrying
// the plan's seq/utime. dt comes from plan utimes; handlers never throw (STYLE.md 6).
#pragma once

#include <lcm/lcm-cpp.hpp>
#include <optional>
#include <string>

#include "common/node.h"
#include "feedforward/feedforward_controller.h"
#include "occ/obstacle_t.hpp"
#include "occ/wheel_speeds_t.hpp"
#include "occ/wheel_state_t.hpp"

namespace occ::ff {

class FeedforwardNode {
 public:
  // Subscribes on `lcm`; `lcm` must outlive the node.
  FeedforwardNode(lcm::LCM& lcm, const FeedforwardConfig& config, std::string input_channel,
                  std::string output_channel);
  FeedforwardNode(const FeedforwardNode&) = delete;
  FeedforwardNode& operator=(const FeedforwardNode&) = delete;

  const HealthCounters& counters() const { return counters_; }

 private:
  void OnPlan(const occ::wheel_speeds_t& msg);
  void OnWheelState(const occ::wheel_state_t& msg);
  void OnObstacle(const occ::obstacle_t& msg);
  void Warn(Throttle& throttle, const std::string& text);

  lcm::LCM& lcm_;
  FeedforwardController controller_;
  std::string output_channel_;
  HealthCounters counters_;
  std::optional<WheelState> state_;
  int64_t state_utime_ = -1;
  int64_t last_plan_utime_ = -1;
  std::string last_phase_ = "idle";
  Throttle obstacle_log_;
  Throttle plan_log_;
  Throttle state_log_;
};

}  // namespace occ::ff
