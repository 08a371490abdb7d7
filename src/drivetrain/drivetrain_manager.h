// Drivetrain manager logic: motor ticks -> wheel state, wheel set-points -> motor
// commands with limits, and the stale set-point hold. Pure, with explicit tick times.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "common/tick_clock.h"
#include "drivetrain/drivetrain_model.h"
#include "drivetrain/setpoint_shaper.h"

namespace occ::drivetrain {

struct DrivetrainConfig {
  ShaperLimits limits;
  // A set-point older than this at a motor tick (tick clock) -> hold zero speed.
  double setpoint_timeout_s = 0.020;
  // Upper bound on the dt between set-points used by the limits.
  double max_step_s = 0.05;
  // Lockstep graphs (drivetrain_node.h): how long (wall clock) a motor tick may wait for
  // the set-point of the tick before it; 0 = never wait.
  double setpoint_sync_wait_s = 0.0;
};

// Throws ConfigError naming file, key and value.
DrivetrainConfig LoadDrivetrainConfig(const std::string& path);
DrivetrainConfig ParseDrivetrainConfig(const std::string& yaml, const std::string& origin);

enum class HoldEvent { kNone, kEntered, kLeft };

struct TickResult {
  WheelState wheel;
  int invalid_wheels = 0;
  // Set while holding: the zero command to publish for this tick.
  std::optional<MotorCommand> hold_command;
  HoldEvent event = HoldEvent::kNone;
  double setpoint_age_s = 0.0;  // age of the newest set-point at this tick
  // The tick starts a new epoch (common/tick_clock.h StartsNewEpoch): the set-points of the
  // old one are forgotten and driving starts from rest, as at start-up.
  bool new_epoch = false;
};

struct SetpointResult {
  std::optional<MotorCommand> command;  // empty if the set-point was rejected or stale
  bool stale = false;                   // older than the timeout at the newest tick
  bool future = false;                  // rejected: too far ahead of the newest tick
  HoldEvent event = HoldEvent::kNone;
};

class DrivetrainManager {
 public:
  DrivetrainManager(const DrivetrainConfig& config, const DrivetrainModel& model);

  // One motor tick. Before the first set-point the manager holds, with the age
  // counted from the first tick; so it does after a tick that starts a new epoch.
  TickResult OnMotorState(const MotorState& m);
  // A set-point; rejected if non-finite, more than kMaxFutureUs ahead of the newest tick
  // (common/tick_clock.h) or not newer than the newest accepted one; ignored (stale) if
  // older than the timeout at the newest tick.
  SetpointResult OnSetpoint(const WheelSetpoints& sp);

  bool holding() const { return holding_; }
  int64_t newest_tick_utime() const { return last_tick_utime_; }
  const DrivetrainModel& model() const { return model_; }
  const DrivetrainConfig& config() const { return config_; }

 private:
  MotorCommand ZeroCommand(int64_t utime, int64_t seq) const;
  int64_t TimeoutUs() const;
  void NewEpoch(TickResult* r);
  void CheckSetpointAge(const MotorState& m, TickResult* r);
  void ResetShapers();

  DrivetrainConfig config_;
  DrivetrainModel model_;
  std::array<SetpointShaper, kNumWheels> shapers_;
  bool holding_ = true;
  int64_t last_setpoint_utime_ = -1;              // newest accepted set-point
  TickClock setpoint_clock_{config_.max_step_s};  // dt of the set-points
  int64_t first_tick_utime_ = -1;                 // of this epoch
  int64_t last_tick_utime_ = -1;                  // newest tick of this epoch
};

}  // namespace occ::drivetrain
