// Wiring of the drivetrain manager to LCM:
//   OCC_MOTOR_STATE -> OCC_WHEEL_STATE (same seq/utime), and while holding a zero
//   OCC_MOTOR_CMD for the tick; set-point channel -> OCC_MOTOR_CMD (seq/utime of the
//   set-point).
#pragma once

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

 private:
  void OnMotorState(const occ::motor_state_t& msg);
  void OnSetpoint(const occ::wheel_speeds_t& msg);
  void LogHold(HoldEvent event, double age_s, int64_t seq);

  lcm::LCM& lcm_;
  DrivetrainManager manager_;
  std::string setpoint_channel_;
  HealthCounters counters_;
  int64_t last_tick_seq_ = -1;
  Throttle invalid_log_;
  Throttle reject_log_;
};

}  // namespace occ::drivetrain
