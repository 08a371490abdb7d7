// Wiring of the drivetrain manager to LCM:
//   OCC_MOTOR_STATE -> OCC_WHEEL_STATE (same seq/utime), and while holding a zero
//   OCC_MOTOR_CMD for the tick; set-point channel -> OCC_MOTOR_CMD (seq/utime of the
//   set-point).
//
// Lockstep (setpoint_sync_wait_s > 0): a motor tick is handled once the set-point of the
// tick handled before it has come, as the simulator's lockstep orders them anyway, at most
// setpoint_sync_wait_s of wall time. In a replay the log player sends ticks on its own
// clock and runs ahead of the cascade after a stall; waiting keeps the newest tick, which
// the hold and a set-point's staleness are judged against, the same as in the recorded
// run. A tick whose wait expires is handled, counted as dropped, and the node stops
// waiting until a set-point for the newest handled tick comes (a dead cascade then holds
// in tick time as usual, after one wait).
#pragma once

#include <deque>
#include <lcm/lcm-cpp.hpp>
#include <string>

#include "common/node.h"
#include "drivetrain/drivetrain_manager.h"
#include "occ/motor_state_t.hpp"
#include "occ/wheel_speeds_t.hpp"

namespace occ::drivetrain {

class DrivetrainNode {
 public:
  // Subscribes on `lcm` (which must outlive the node); set-points on `setpoint_channel`.
  // `queue_capacity`: of each subscription (common/node.h kControlQueue; deeper in a replay).
  DrivetrainNode(lcm::LCM& lcm, const DrivetrainConfig& config, const DrivetrainModel& model,
                 const std::string& setpoint_channel, int queue_capacity = kControlQueue);
  DrivetrainNode(const DrivetrainNode&) = delete;
  DrivetrainNode& operator=(const DrivetrainNode&) = delete;

  const HealthCounters& counters() const { return counters_; }

  // Handles the waiting ticks if their wait has expired at monotonic time `now_us`.
  void OnWall(int64_t now_us);
  // Monotonic time at which OnWall() must run next, or -1 if no tick waits.
  int64_t deadline_us() const { return waiting_.empty() ? -1 : waiting_deadline_us_; }
  size_t waiting() const { return waiting_.size(); }

 private:
  void OnMotorState(const occ::motor_state_t& msg);
  void HandleTick(const occ::motor_state_t& msg);
  void HandleReadyTicks();
  bool ReadyForTick() const;
  void OnSetpoint(const occ::wheel_speeds_t& msg);
  void HandleSetpoint(const occ::wheel_speeds_t& msg);
  void LogHold(HoldEvent event, double age_s, int64_t seq);

  lcm::LCM& lcm_;
  DrivetrainManager manager_;
  std::string setpoint_channel_;
  HealthCounters counters_;
  int64_t last_tick_seq_ = -1;      // newest tick handled
  int64_t last_setpoint_seq_ = -1;  // newest set-point received
  bool sync_ = false;               // waiting for set-points (lockstep)
  std::deque<occ::motor_state_t> waiting_;
  int64_t waiting_deadline_us_ = 0;  // of the oldest waiting tick
  Throttle invalid_log_;
  Throttle reject_log_;
};

}  // namespace occ::drivetrain
