// Planar control: operator command (v, omega) -> four wheel rim speeds of the
// skid-steered robot (thesis §4.2.3, "planar control" block).
//
// Pure logic, no clock and no LCM (docs/STYLE.md 2): the node calls SetCommand() when a
// teleop message arrives and Step() on every wheel-state tick with dt from the
// tick timestamps. All times are tick-clock microseconds.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "common/robot_config.h"
#include "common/tick_clock.h"

namespace occ::planar {

struct PlanarConfig {
  double w_front_m = 0.160;  // lateral distance front wheels - COM (robot.yaml)
  double w_rear_m = 0.110;   // lateral distance rear wheels - COM (robot.yaml)
  // Commands beyond these are rejected (not clipped): a wrong unit or sign upstream
  // must show up in the rejected counter, not as a silently saturated drive.
  double max_linear_speed_m_s = 0.10;
  double max_angular_speed_rad_s = 1.0;
  // Largest rim speed of any wheel (the drivetrain's max_speed_m_s): a command that would
  // exceed it is scaled down as a whole, so the turning radius v / omega is kept instead
  // of the drivetrain clipping single wheels.
  double max_wheel_speed_m_s = 0.10;
  // Rate limits on the body speeds, applied to commanded motion.
  double linear_accel_m_s2 = 0.10;
  double angular_accel_rad_s2 = 1.0;
  // Rate limits when stopping (deadman released, stale or missing command).
  double stop_linear_decel_m_s2 = 0.20;
  double stop_angular_decel_rad_s2 = 2.0;
  // A command older than this (tick clock) is stale; 0 = never stale. The stop ramp ends by
  // then: it starts once the command's age plus StopRampSeconds() reaches the timeout.
  double teleop_timeout_s = 0.5;
  // Upper bound on the dt of one step, so a gap in the ticks cannot jump the speeds.
  double max_step_s = 0.05;
  // Lockstep with a tick-clock teleop (planar_node.h): how long (wall clock) a tick may
  // wait for the teleop's command that answers it; 0 = never wait.
  double teleop_sync_wait_s = 0.05;
  // Wait for the tick's command from the very first tick, not only once the teleop has
  // been seen answering ticks: the start of a lockstep run (and of its replay) is then
  // deterministic too. For graphs whose teleop is a tick-clock mission.
  bool teleop_sync_from_start = false;
};

// Loads config/planar_control.yaml; geometry comes from the robot config.
// Throws ConfigError naming file, key and value.
PlanarConfig LoadPlanarConfig(const std::string& path, const RobotConfig& robot);
// Same, from YAML text (tests); `origin` names it in errors.
PlanarConfig ParsePlanarConfig(const std::string& yaml, const std::string& origin,
                               const RobotConfig& robot);

struct BodySpeed {
  double linear_m_s = 0.0;     // positive = forward
  double angular_rad_s = 0.0;  // positive = turn left
};

// Skid-steer mapping: left wheels v - omega*w, right wheels v + omega*w, with w = w_front
// for the front pair and w_rear for the rear pair. Rim speeds, positive = forward,
// order FL, FR, RR, RL.
std::array<double, kNumWheels> SkidSteer(const BodySpeed& body, double w_front_m, double w_rear_m);

// Scales (v, omega) down together so that no wheel of SkidSteer() exceeds max_wheel_m_s.
BodySpeed LimitWheelSpeed(const BodySpeed& body, double w_front_m, double w_rear_m,
                          double max_wheel_m_s);

// Moves `current` towards `target` by at most max_rate * dt.
double RateLimit(double current, double target, double max_rate, double dt_s);

// Time the stop ramp needs to bring `body` to zero at the stop decelerations (linear and
// angular speed ramp together; the slower of the two sets the time).
double StopRampSeconds(const BodySpeed& body, double stop_linear_decel_m_s2,
                       double stop_angular_decel_rad_s2);

struct TeleopCommand {
  double linear_speed_m_s = 0.0;
  double angular_speed_rad_s = 0.0;
  bool deadman = false;
  std::string source;  // teleop_t.source: "gamepad", "keyboard", "mission", ...
};

// What became of an offered command.
enum class Offer { kTaken, kInvalid, kOtherSource };

// kGoingStale: the command is not stale yet, but the stop ramp from the current speeds
// would not end by the timeout if it started a tick later, so the speeds ramp to zero
// already (until a fresh command arrives).
enum class CommandState { kNone, kActive, kDeadmanReleased, kGoingStale, kStale };
const char* ToString(CommandState s);

struct PlanarOutput {
  std::array<double, kNumWheels> speed_m_s{};
  BodySpeed body;
  bool enable = false;  // false once stopped for lack of a live command
  CommandState state = CommandState::kNone;
  double command_age_s = -1.0;  // tick time since the command arrived; < 0 without one
  double stop_ramp_s = 0.0;     // StopRampSeconds() of `body`
};

class PlanarController {
 public:
  explicit PlanarController(const PlanarConfig& config) : config_(config) {}

  // Accepts a command that arrived at tick time `arrival_utime` (the newest tick seen
  // when it arrived; < 0 if no tick has been seen yet: the next Step() stamps it).
  // Returns false and keeps the previous command if it is non-finite or out of range, or
  // comes from another source than the one that has the robot (see Take()).
  bool SetCommand(const TeleopCommand& cmd, int64_t arrival_utime) {
    return Take(cmd, arrival_utime) == Offer::kTaken;
  }
  // The same, saying why a command was not taken. One source at a time: the first source
  // heard has the robot until it has been silent for teleop_timeout_s; another source's
  // command is refused meanwhile (kOtherSource), except a stop (deadman released or zero
  // speeds), which is always taken.
  Offer Take(const TeleopCommand& cmd, int64_t arrival_utime);
  // The source that has the robot ("" before the first command).
  const std::string& source() const { return source_; }
  // The tick clock went back (a new epoch: planar_node.h). The command and the source that
  // has the robot were timed on the old clock, kept they would never go stale (or never be
  // silent) until the new clock caught up: both are dropped, and the speeds ramp to zero
  // from where they are until a command comes.
  void NewEpoch();

  // One tick at tick time `tick_utime`; dt_s is clamped to [0, max_step_s].
  //
  // Staleness (teleop_timeout_s > 0): a tick tracks the command only if the stop ramp from
  // the speeds it would reach still ends by the timeout (age + StopRampSeconds() <=
  // timeout); else the speeds ramp to zero from this tick on (kGoingStale) until a fresh
  // command arrives. So the plan is zero at every tick whose command age is at least the
  // timeout, as long as ticks are at most max_step_s apart. Clamp: a tick with age 0 (the
  // command arrived for it) always tracks, so if the ramp needs more than the whole
  // timeout it starts at the first tick with age > 0 and ends after the timeout.
  PlanarOutput Step(int64_t tick_utime, double dt_s);
  // The same with dt from the previous tick's utime (common/tick_clock.h): what the node
  // and the in-process composition call.
  PlanarOutput Step(int64_t tick_utime) { return Step(tick_utime, clock_.Advance(tick_utime)); }

  const PlanarConfig& config() const { return config_; }

 private:
  CommandState Classify(int64_t tick_utime) const;

  PlanarConfig config_;
  TickClock clock_{config_.max_step_s};
  TeleopCommand command_;
  bool has_command_ = false;
  int64_t arrival_utime_ = -1;
  std::string source_;           // the source that has the robot
  int64_t source_utime_ = -1;    // tick time of its newest command
  bool stopping_early_ = false;  // kGoingStale ramp under way; cleared by a new command
  BodySpeed body_;
};

}  // namespace occ::planar
