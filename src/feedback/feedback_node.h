// Wiring of the feedback controller to LCM, for occ_feedback and occ_composed alike:
//   OCC_WHEEL_STATE + set-points (input channel) in; corrected set-points (output
//   channel, same seq/utime) and OCC_FB_STATUS out, one each per input set-point.
// Join (common/tick_join.h): the set-points are the ticks; a wheel state is held until
// the set-points of its tick come, and set-points that overtake their tick's wheel state
// wait for it until the next set-points, so the output does not depend on arrival timing.
#pragma once

#include <lcm/lcm-cpp.hpp>
#include <string>

#include "common/stage.h"
#include "common/tick_join.h"
#include "feedback/feedback_controller.h"
#include "occ/wheel_speeds_t.hpp"
#include "occ/wheel_state_t.hpp"

namespace occ::feedback {

class FeedbackNode : public StageNode {
 public:
  FeedbackNode(lcm::LCM& lcm, const Config& config, std::string input_channel,
               std::string output_channel, int queue_capacity = kControlQueue);

  const HealthCounters& counters() const override { return counters_; }

 private:
  void Feed(const occ::wheel_state_t& msg);
  void Process(const occ::wheel_speeds_t& msg);

  lcm::LCM& lcm_;
  Mode mode_;
  FeedbackController controller_;
  std::string output_channel_;
  HealthCounters counters_;
  TickJoin<occ::wheel_speeds_t> join_;  // set-points are the ticks
  Throttle reject_log_;
  Throttle stale_log_;
};

}  // namespace occ::feedback
