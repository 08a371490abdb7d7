#include "planar_control/planar_controller.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "common/config.h"
#include "common/enum_names.h"

namespace occ::planar {
namespace {

PlanarConfig ReadPlanarConfig(const ConfigReader& c, const RobotConfig& robot) {
  PlanarConfig p;
  p.w_front_m = robot.geometry.w_front_m;
  p.w_rear_m = robot.geometry.w_rear_m;
  p.max_linear_speed_m_s = c.GetDouble("max_linear_speed_m_s", Range::Closed(1e-3, 1.0));
  p.max_angular_speed_rad_s = c.GetDouble("max_angular_speed_rad_s", Range::Closed(1e-3, 10.0));
  p.max_wheel_speed_m_s =
      c.GetDouble("max_wheel_speed_m_s", p.max_wheel_speed_m_s, Range::Closed(1e-3, 1.0));
  p.linear_accel_m_s2 = c.GetDouble("linear_accel_m_s2", Range::Closed(1e-3, 10.0));
  p.angular_accel_rad_s2 = c.GetDouble("angular_accel_rad_s2", Range::Closed(1e-3, 100.0));
  p.stop_linear_decel_m_s2 = c.GetDouble("stop_linear_decel_m_s2", Range::Closed(1e-3, 10.0));
  p.stop_angular_decel_rad_s2 =
      c.GetDouble("stop_angular_decel_rad_s2", Range::Closed(1e-3, 100.0));
  p.teleop_timeout_s = c.GetDouble("teleop_timeout_s", Range::Closed(0.0, 60.0));
  p.max_step_s = c.GetDouble("max_step_s", p.max_step_s, Range::Closed(1e-4, 1.0));
  p.teleop_sync_wait_s =
      c.GetDouble("teleop_sync_wait_s", p.teleop_sync_wait_s, Range::Closed(0.0, 10.0));
  p.teleop_sync_from_start = c.GetBool("teleop_sync_from_start", p.teleop_sync_from_start);
  c.Finish();
  return p;
}

bool Finite(const TeleopCommand& c) {
  return std::isfinite(c.linear_speed_m_s) && std::isfinite(c.angular_speed_rad_s);
}

// Floating-point margins of the stop ramp, in seconds of ramp time. A tick may track the
// command while age + ramp time exceeds the timeout by at most kTrackSlackS (rounding of
// the speeds); a ramp step reaches zero when at most kSnapSlackS of ramp time would be
// left (the residue of summing the steps). kSnapSlackS > kTrackSlackS, so a ramp whose
// time fits the timeout ends exactly at the tick where the age equals the timeout.
constexpr double kTrackSlackS = 1e-10;
constexpr double kSnapSlackS = 1e-9;

// One step of a ramp to zero at `decel` over dt_s.
double RampToZero(double current, double decel, double dt_s) {
  if (std::abs(current) <= decel * (dt_s + kSnapSlackS)) return 0.0;
  return current - std::copysign(decel * dt_s, current);
}

}  // namespace

PlanarConfig LoadPlanarConfig(const std::string& path, const RobotConfig& robot) {
  return ReadPlanarConfig(ConfigReader::FromFile(path), robot);
}

PlanarConfig ParsePlanarConfig(const std::string& yaml, const std::string& origin,
                               const RobotConfig& robot) {
  return ReadPlanarConfig(ConfigReader::FromString(yaml, origin), robot);
}

std::array<double, kNumWheels> SkidSteer(const BodySpeed& body, double w_front_m, double w_rear_m) {
  std::array<double, kNumWheels> out{};
  for (int i = 0; i < kNumWheels; ++i) {
    const double w = IsFront(i) ? w_front_m : w_rear_m;
    const double side = IsLeft(i) ? -1.0 : 1.0;  // turning left slows the left wheels
    out[i] = body.linear_m_s + side * body.angular_rad_s * w;
  }
  return out;
}

BodySpeed LimitWheelSpeed(const BodySpeed& body, double w_front_m, double w_rear_m,
                          double max_wheel_m_s) {
  const double peak =
      std::abs(body.linear_m_s) + std::abs(body.angular_rad_s) * std::max(w_front_m, w_rear_m);
  if (peak <= max_wheel_m_s) return body;
  const double k = max_wheel_m_s / peak;
  return {body.linear_m_s * k, body.angular_rad_s * k};
}

double RateLimit(double current, double target, double max_rate, double dt_s) {
  const double step = max_rate * dt_s;
  return current + std::clamp(target - current, -step, step);
}

double StopRampSeconds(const BodySpeed& body, double stop_linear_decel_m_s2,
                       double stop_angular_decel_rad_s2) {
  return std::max(std::abs(body.linear_m_s) / stop_linear_decel_m_s2,
                  std::abs(body.angular_rad_s) / stop_angular_decel_rad_s2);
}

const char* ToString(CommandState s) {
  static constexpr std::array<const char*, 5> kNames = {"no command", "running", "deadman released",
                                                        "teleop going stale", "stale teleop"};
  return EnumName(s, kNames, "?");
}

Offer PlanarController::Take(const TeleopCommand& cmd, int64_t arrival_utime) {
  if (!Finite(cmd) || std::abs(cmd.linear_speed_m_s) > config_.max_linear_speed_m_s ||
      std::abs(cmd.angular_speed_rad_s) > config_.max_angular_speed_rad_s) {
    return Offer::kInvalid;
  }
  const int64_t timeout_us = std::llround(config_.teleop_timeout_s * 1e6);
  const bool owner_silent =
      source_utime_ < 0 || arrival_utime < 0 || arrival_utime - source_utime_ > timeout_us;
  const bool stop = !cmd.deadman || (cmd.linear_speed_m_s == 0.0 && cmd.angular_speed_rad_s == 0.0);
  if (!source_.empty() && cmd.source != source_ && !owner_silent) {
    if (!stop) return Offer::kOtherSource;
  } else {
    source_ = cmd.source;
    source_utime_ = arrival_utime;
  }
  command_ = cmd;
  has_command_ = true;
  arrival_utime_ = arrival_utime;
  stopping_early_ = false;
  return Offer::kTaken;
}

void PlanarController::NewEpoch() {
  command_ = TeleopCommand{};
  has_command_ = false;
  arrival_utime_ = -1;
  source_.clear();
  source_utime_ = -1;
  stopping_early_ = false;
  clock_.Restart();
}

CommandState PlanarController::Classify(int64_t tick_utime) const {
  if (!has_command_) return CommandState::kNone;
  const int64_t timeout_us = std::llround(config_.teleop_timeout_s * 1e6);
  if (timeout_us > 0 && tick_utime - arrival_utime_ > timeout_us) {
    return CommandState::kStale;
  }
  return command_.deadman ? CommandState::kActive : CommandState::kDeadmanReleased;
}

PlanarOutput PlanarController::Step(int64_t tick_utime, double dt_s) {
  if (has_command_ && arrival_utime_ < 0) arrival_utime_ = tick_utime;
  if (!source_.empty() && source_utime_ < 0) source_utime_ = tick_utime;
  const double dt = std::clamp(dt_s, 0.0, config_.max_step_s);
  PlanarOutput out;
  out.state = Classify(tick_utime);
  const int64_t age_us = has_command_ ? tick_utime - arrival_utime_ : -1;
  out.command_age_s = has_command_ ? 1e-6 * static_cast<double>(age_us) : -1.0;
  const double stop_lin = config_.stop_linear_decel_m_s2;
  const double stop_ang = config_.stop_angular_decel_rad_s2;
  if (out.state == CommandState::kActive) {
    const BodySpeed target =
        LimitWheelSpeed({command_.linear_speed_m_s, command_.angular_speed_rad_s},
                        config_.w_front_m, config_.w_rear_m, config_.max_wheel_speed_m_s);
    const BodySpeed next{
        RateLimit(body_.linear_m_s, target.linear_m_s, config_.linear_accel_m_s2, dt),
        RateLimit(body_.angular_rad_s, target.angular_rad_s, config_.angular_accel_rad_s2, dt)};
    // Tracking this tick is allowed if a stop ramp from `next`, starting at the next tick,
    // still ends by the timeout: that ramp's first step starts from this tick's time.
    if (!stopping_early_ && config_.teleop_timeout_s > 0.0 && age_us > 0 &&
        out.command_age_s + StopRampSeconds(next, stop_lin, stop_ang) >
            config_.teleop_timeout_s + kTrackSlackS) {
      stopping_early_ = true;
    }
    if (stopping_early_) {
      out.state = CommandState::kGoingStale;
    } else {
      body_ = next;
    }
  }
  if (out.state != CommandState::kActive) {
    body_.linear_m_s = RampToZero(body_.linear_m_s, stop_lin, dt);
    body_.angular_rad_s = RampToZero(body_.angular_rad_s, stop_ang, dt);
  }
  out.body = body_;
  out.stop_ramp_s = StopRampSeconds(body_, stop_lin, stop_ang);
  out.speed_m_s = SkidSteer(body_, config_.w_front_m, config_.w_rear_m);
  const bool moving = body_.linear_m_s != 0.0 || body_.angular_rad_s != 0.0;
  out.enable = out.state == CommandState::kActive || moving;
  return out;
}

}  // namespace occ::planar
