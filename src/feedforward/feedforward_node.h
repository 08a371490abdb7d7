// Wiring of feedforward to LCM: the plan (--input), OCC_WHEEL_STATE and OCC_OBSTACLE in;
// set-points (--output) and OCC_FF_STATUS out, one each when a plan arrives, carrying
// the plan's seq/utime. dt and staleness are the library's; handlers never throw
// (docs/STYLE.md 6).
// Join (common/tick_join.h): a plan is combined with the wheel state of its own tick and
// with the announcements made up to its tick (obstacle_t.tick_seq; one tied to no tick is
// taken on arrival), never with whatever arrived last; a plan that overtakes its tick's
// wheel state waits for it until the next plan. So the node's output does not depend on
// arrival timing (replays are identical).
#pragma once

#include <lcm/lcm-cpp.hpp>
#include <string>

#include "common/stage.h"
#include "common/tick_join.h"
#include "feedforward/feedforward_controller.h"
#include "occ/obstacle_t.hpp"
#include "occ/wheel_speeds_t.hpp"
#include "occ/wheel_state_t.hpp"

namespace occ::ff {

class FeedforwardNode : public StageNode {
 public:
  FeedforwardNode(lcm::LCM& lcm, const FeedforwardConfig& config, std::string input_channel,
                  std::string output_channel, int queue_capacity = kControlQueue);

  const HealthCounters& counters() const override { return counters_; }

 private:
  void Process(const occ::wheel_speeds_t& msg);
  void Announce(const occ::obstacle_t& msg);
  void Warn(Throttle& throttle, const std::string& text);

  lcm::LCM& lcm_;
  FeedforwardController controller_;
  std::string output_channel_;
  HealthCounters counters_;
  TickJoin<occ::wheel_speeds_t> join_;  // plans are the ticks
  std::string last_phase_ = "idle";
  Throttle obstacle_log_;
  Throttle plan_log_;
  Throttle state_log_;
};

}  // namespace occ::ff
