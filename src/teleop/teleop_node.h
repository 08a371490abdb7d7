// Teleop sources wired to LCM. Each publishes teleop_t on OCC_TELEOP; missions also
// publish obstacle_t on OCC_OBSTACLE at their announced times.
//   mission, clock ticks: one command per OCC_WHEEL_STATE tick, utime = the tick's utime,
//                         tick_seq = the tick's seq, mission time = the sum of the steps
//                         between tick utimes (lockstep-safe), each in [0, kMaxFutureUs]
//   mission, clock wall:  one command per timer period, utime = wall clock
//   gamepad / keyboard:   one command per timer period, utime = wall clock
// Every source sends a stop (deadman released) when it ends. The gamepad's and keyboard's
// operator actions (operator_actions.h) go out on OCC_OBSTACLE and OCC_ESTOP.
#pragma once

#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <string>

#include "common/node.h"
#include "teleop/gamepad_device.h"
#include "teleop/keyboard_mapper.h"
#include "teleop/mission_runner.h"
#include "teleop/operator_actions.h"
#include "teleop/teleop_config.h"

namespace occ::teleop {

class MissionNode {
 public:
  MissionNode(lcm::LCM& lcm, const Mission& mission);
  MissionNode(const MissionNode&) = delete;
  MissionNode& operator=(const MissionNode&) = delete;

  // Follow the tick clock: subscribes OCC_WHEEL_STATE.
  void SubscribeTicks();
  // One wheel-state tick. Mission time advances by the step from the tick before, but not
  // back (a tick source that restarted its clock: the mission goes on where it was) and by
  // at most kMaxFutureUs (common/tick_clock.h): one forged far-future tick would end the
  // mission at once. A longer step is counted in `rejected`.
  void OnTick(int64_t utime, int64_t seq);
  // One step of mission time at `clock_utime` (also the messages' utime); `tick_seq`: the
  // wheel-state tick it answers, -1 on the wall clock.
  void OnClock(int64_t clock_utime, int64_t tick_seq) { Step(clock_utime, clock_utime, tick_seq); }
  bool done() const { return done_; }
  const HealthCounters& counters() const { return counters_; }

 private:
  // Mission time at `clock_us`, messages stamped `utime`.
  void Step(int64_t clock_us, int64_t utime, int64_t tick_seq);

  lcm::LCM& lcm_;
  MissionRunner runner_;
  std::string source_;
  HealthCounters counters_;
  int64_t last_tick_utime_ = -1;
  int64_t tick_clock_us_ = -1;  // mission clock on the ticks (starts at the first tick's utime)
  int64_t seq_ = 0;
  int64_t obstacle_seq_ = 0;
  int last_segment_ = -2;
  bool done_ = false;
};

class GamepadNode {
 public:
  GamepadNode(lcm::LCM& lcm, const GamepadConfig& config, const AnnounceConfig& announce = {});
  int fd() const { return device_ ? device_->fd() : -1; }
  void OnReadable();
  // Publishes the current command; reopens a lost device every reconnect period.
  void OnTimer(int64_t now_us);
  void PublishStop();
  const HealthCounters& counters() const { return counters_; }

 private:
  void Publish(const PadCommand& c);
  void TryOpen(int64_t now_us);

  lcm::LCM& lcm_;
  GamepadConfig config_;
  GamepadMapper mapper_;
  OperatorActions actions_;
  std::unique_ptr<GamepadDevice> device_;
  HealthCounters counters_;
  int64_t next_open_us_ = 0;
  int64_t seq_ = 0;
  bool reported_missing_ = false;
  bool unplugged_ = false;  // lost after being open: health says "unplugged" until reopened
};

class KeyboardNode {
 public:
  KeyboardNode(lcm::LCM& lcm, const KeyboardConfig& config, const AnnounceConfig& announce = {});
  // Handles the bytes read from the terminal.
  void OnBytes(const std::string& bytes);
  void OnTimer();
  void PublishStop();
  bool quit() const { return quit_; }
  const HealthCounters& counters() const { return counters_; }

 private:
  void Publish(const KeyCommand& c);

  lcm::LCM& lcm_;
  KeyboardMapper mapper_;
  OperatorActions actions_;
  HealthCounters counters_;
  int64_t seq_ = 0;
  bool quit_ = false;
};

// A poll loop over LCM and one optional descriptor with a periodic timer; publishes
// health at 10 Hz; returns on SIGINT/SIGTERM or when keep_going() is false.
struct LoopOptions {
  std::string node_name = "teleop";
  int64_t period_us = 50000;
  std::function<int()> extra_fd;  // -1 = none right now
  std::function<void()> on_readable;
  std::function<void(int64_t now_us)> on_timer;
  std::function<bool()> keep_going;
};
int RunLoop(lcm::LCM& lcm, const HealthCounters& counters, const LoopOptions& options);

}  // namespace occ::teleop
