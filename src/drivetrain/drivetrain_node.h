// Wiring of the drivetrain manager to LCM:
//   OCC_MOTOR_STATE -> OCC_WHEEL_STATE (same seq/utime), and while holding (a stale
//   set-point, or a drive not usable) a zero OCC_MOTOR_CMD for the tick; set-point channel
//   -> OCC_MOTOR_CMD (seq/utime of the set-point; none during the drive hold).
//
// Join (common/tick_join.h): ticks come from outside the cascade (the bridge, the
// simulator, a log player), so they queue. With setpoint_sync_wait_s > 0 (lockstep) a
// motor tick is handled once the set-point answering the tick handled before it has come,
// at most setpoint_sync_wait_s of wall time, as the simulator's lockstep orders them
// anyway: in a replay the log player runs ahead of the cascade after a stall, and waiting
// keeps the newest tick, which the hold and a set-point's staleness are judged against,
// the same as in the recorded run. Set-points are handled on arrival.
#pragma once

#include <lcm/lcm-cpp.hpp>
#include <string>

#include "common/stage.h"
#include "common/tick_join.h"
#include "drivetrain/drivetrain_manager.h"
#include "occ/motor_state_t.hpp"
#include "occ/wheel_speeds_t.hpp"

namespace occ::drivetrain {

class DrivetrainNode : public StageNode {
 public:
  // Subscribes on `lcm` (which must outlive the node); set-points on `setpoint_channel`.
  // `queue_capacity`: of each subscription (common/node.h kControlQueue; deeper in a replay).
  DrivetrainNode(lcm::LCM& lcm, const DrivetrainConfig& config, const DrivetrainModel& model,
                 const std::string& setpoint_channel, int queue_capacity = kControlQueue);

  const HealthCounters& counters() const override { return counters_; }

  // Handles the waiting ticks if their wait has expired at monotonic time `now_us`.
  void OnWall(int64_t now_us) override { join_.OnWall(now_us); }
  // Monotonic time at which OnWall() must run next, or -1 if no tick waits.
  int64_t deadline_us() const override { return join_.deadline_us(); }
  size_t waiting() const { return join_.waiting(); }
  // Times the drive hold was entered (a drive not usable), and new tick epochs (a tick far
  // behind the newest: drivetrain_manager.h), each also logged.
  int64_t drive_holds() const { return drive_holds_; }
  int64_t new_epochs() const { return new_epochs_; }

 private:
  void HandleTick(const occ::motor_state_t& msg);
  void HandleSetpoint(const occ::wheel_speeds_t& msg);
  std::string RefusalReason(const SetpointResult& r) const;
  void UpdateState();
  void LogHold(HoldEvent event, double age_s, int64_t seq);
  void LogNewEpoch(const occ::motor_state_t& msg, int64_t newest_utime);
  void LogDriveHold(const TickResult& r, const occ::motor_state_t& msg);

  lcm::LCM& lcm_;
  DrivetrainManager manager_;
  std::string setpoint_channel_;
  HealthCounters counters_;
  TickJoin<occ::motor_state_t> join_;
  int64_t last_tick_seq_ = -1;  // newest tick handled
  int64_t drive_holds_ = 0;
  int64_t new_epochs_ = 0;
  Throttle invalid_log_;
  Throttle reject_log_;
  Throttle epoch_log_;
};

}  // namespace occ::drivetrain
