// Drivetrain manager logic: motor ticks -> wheel state, wheel set-points -> motor
// commands with limits, the stale set-point hold and the drive hold. Pure, with explicit
// tick times.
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
  // Set while holding (either hold): the zero command to publish for this tick.
  std::optional<MotorCommand> hold_command;
  HoldEvent event = HoldEvent::kNone;  // of the set-point hold
  bool setpoint_stale = false;         // the set-point hold commands zero at this tick
  double setpoint_age_s = 0.0;         // age of the newest set-point at this tick
  // The tick starts a new epoch (common/tick_clock.h StartsNewEpoch): the set-points of the
  // old one are forgotten and driving starts from rest, as at start-up.
  bool new_epoch = false;
  HoldEvent drive_event = HoldEvent::kNone;  // of the drive hold
  unsigned unusable_drives = 0;              // bit i: drive i is not motor_status::Usable
};

struct SetpointResult {
  std::optional<MotorCommand> command;  // empty if the set-point was rejected, stale or held
  bool stale = false;                   // older than the timeout at the newest tick
  bool future = false;                  // rejected: too far ahead of the newest tick
  bool drives_held = false;             // taken, but the drive hold commands zero
  HoldEvent event = HoldEvent::kNone;
};

class DrivetrainManager {
 public:
  DrivetrainManager(const DrivetrainConfig& config, const DrivetrainModel& model);

  // One motor tick. Before the first set-point the manager holds, with the age
  // counted from the first tick; so it does after a tick that starts a new epoch.
  //
  // Drive hold: while any drive is not usable (motor_status::Usable: fault, heartbeat lost,
  // no data, not Operation Enabled), every tick commands all four drives to zero, so a
  // skid-steer robot with one dead wheel does not drive on the other three; once all four
  // are usable, driving resumes from rest. Exception: all four drives report no status bit
  // at all. They are disabled together and nothing reports a failure: that is the
  // simulator's status before its first command and after one with enable = false (it
  // reports Operation Enabled only while commanded enabled, where the bridge keeps its
  // drives enabled), and holding then would keep its drives disabled for ever.
  TickResult OnMotorState(const MotorState& m);
  // A set-point; rejected if non-finite, more than kMaxFutureUs ahead of the newest tick
  // (common/tick_clock.h) or not newer than the newest accepted one; ignored (stale) if
  // older than the timeout at the newest tick. During the drive hold an accepted set-point
  // keeps the set-point hold off but gives no command.
  SetpointResult OnSetpoint(const WheelSetpoints& sp);

  // Either hold.
  bool holding() const { return holding_ || drives_held_; }
  bool drives_held() const { return drives_held_; }
  int64_t newest_tick_utime() const { return last_tick_utime_; }
  const DrivetrainModel& model() const { return model_; }
  const DrivetrainConfig& config() const { return config_; }

 private:
  MotorCommand ZeroCommand(int64_t utime, int64_t seq) const;
  int64_t TimeoutUs() const;
  void NewEpoch(TickResult* r);
  void CheckSetpointAge(const MotorState& m, TickResult* r);
  void CheckDrives(const MotorState& m, TickResult* r);
  void ResetShapers();

  DrivetrainConfig config_;
  DrivetrainModel model_;
  std::array<SetpointShaper, kNumWheels> shapers_;
  bool holding_ = true;                           // set-point hold: no fresh set-point
  bool drives_held_ = false;                      // drive hold: a drive is not usable
  int64_t last_setpoint_utime_ = -1;              // newest accepted set-point
  TickClock setpoint_clock_{config_.max_step_s};  // dt of the set-points
  int64_t first_tick_utime_ = -1;                 // of this epoch
  int64_t last_tick_utime_ = -1;                  // newest tick of this epoch
};

}  // namespace occ::drivetrain
