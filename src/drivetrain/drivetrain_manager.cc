#include "drivetrain/drivetrain_manager.h"

#include <algorithm>
#include <cmath>

#include "common/config.h"
#include "common/motor_status.h"

namespace occ::drivetrain {
namespace {

DrivetrainConfig ReadConfig(const ConfigReader& c) {
  DrivetrainConfig d;
  d.limits.max_speed_m_s = c.GetDouble("max_speed_m_s", Range::Closed(1e-3, 1.0));
  d.limits.max_accel_m_s2 = c.GetDouble("max_accel_m_s2", Range::Closed(1e-3, 100.0));
  d.limits.max_jerk_m_s3 = c.GetDouble("max_jerk_m_s3", Range::Closed(1e-3, 1e5));
  d.setpoint_timeout_s = c.GetDouble("setpoint_timeout_s", Range::Closed(1e-3, 1.0));
  d.max_step_s = c.GetDouble("max_step_s", d.max_step_s, Range::Closed(1e-4, 1.0));
  d.setpoint_sync_wait_s =
      c.GetDouble("setpoint_sync_wait_s", d.setpoint_sync_wait_s, Range::Closed(0.0, 10.0));
  c.Finish();
  return d;
}

bool Finite(const WheelSetpoints& sp) {
  return std::all_of(sp.speed_m_s.begin(), sp.speed_m_s.end(),
                     [](double v) { return std::isfinite(v); });
}

// Bit i set: drive i is not usable. None when all four report no status bit at all: disabled
// together, none failed (DrivetrainManager::OnMotorState).
unsigned UnusableDrives(const MotorState& m) {
  if (std::all_of(m.status.begin(), m.status.end(), [](int32_t s) { return s == 0; })) return 0;
  unsigned drives = 0;
  for (int i = 0; i < kNumWheels; ++i) {
    if (!motor_status::Usable(m.status[i])) drives |= 1u << i;
  }
  return drives;
}

}  // namespace

DrivetrainConfig LoadDrivetrainConfig(const std::string& path) {
  return ReadConfig(ConfigReader::FromFile(path));
}

DrivetrainConfig ParseDrivetrainConfig(const std::string& yaml, const std::string& origin) {
  return ReadConfig(ConfigReader::FromString(yaml, origin));
}

DrivetrainManager::DrivetrainManager(const DrivetrainConfig& config, const DrivetrainModel& model)
    : config_(config),
      model_(model),
      shapers_{SetpointShaper(config.limits), SetpointShaper(config.limits),
               SetpointShaper(config.limits), SetpointShaper(config.limits)} {}

int64_t DrivetrainManager::TimeoutUs() const {
  return std::llround(config_.setpoint_timeout_s * 1e6);
}

MotorCommand DrivetrainManager::ZeroCommand(int64_t utime, int64_t seq) const {
  MotorCommand c;
  c.utime = utime;
  c.seq = seq;
  c.enable = false;
  return c;
}

void DrivetrainManager::ResetShapers() {
  for (SetpointShaper& s : shapers_) s.Reset(0.0);
}

TickResult DrivetrainManager::OnMotorState(const MotorState& m) {
  TickResult r;
  r.wheel = MotorToWheel(m, model_);
  r.invalid_wheels =
      static_cast<int>(std::count(r.wheel.valid.begin(), r.wheel.valid.end(), false));
  if (StartsNewEpoch(m.utime, last_tick_utime_)) NewEpoch(&r);
  CheckSetpointAge(m, &r);
  CheckDrives(m, &r);
  return r;
}

// The set-point times of the old epoch mean nothing in the new one (kept, they would make
// every real set-point "not newer" or the newest tick "stale" for good): start as at
// start-up, holding until a set-point comes, from rest.
void DrivetrainManager::NewEpoch(TickResult* r) {
  r->new_epoch = true;
  if (!holding_) r->event = HoldEvent::kEntered;
  holding_ = true;
  ResetShapers();
  setpoint_clock_.Restart();
  last_setpoint_utime_ = -1;
  first_tick_utime_ = -1;
  last_tick_utime_ = -1;
}

void DrivetrainManager::CheckSetpointAge(const MotorState& m, TickResult* r) {
  if (first_tick_utime_ < 0) first_tick_utime_ = m.utime;
  last_tick_utime_ = std::max(last_tick_utime_, m.utime);
  // A set-point taken before the first tick could not be judged then: one far ahead of
  // the first tick is forgotten.
  if (InFarFuture(last_setpoint_utime_, last_tick_utime_)) last_setpoint_utime_ = -1;
  const int64_t reference = last_setpoint_utime_ >= 0 ? last_setpoint_utime_ : first_tick_utime_;
  r->setpoint_age_s = static_cast<double>(m.utime - reference) / 1e6;
  if (m.utime - reference <= TimeoutUs()) return;
  if (!holding_) r->event = HoldEvent::kEntered;
  holding_ = true;
  r->setpoint_stale = true;
  ResetShapers();
  r->hold_command = ZeroCommand(m.utime, m.seq);
}

void DrivetrainManager::CheckDrives(const MotorState& m, TickResult* r) {
  r->unusable_drives = UnusableDrives(m);
  const bool hold = r->unusable_drives != 0;
  if (hold != drives_held_) r->drive_event = hold ? HoldEvent::kEntered : HoldEvent::kLeft;
  drives_held_ = hold;
  if (hold) {
    ResetShapers();
    r->hold_command = ZeroCommand(m.utime, m.seq);
  } else if (r->drive_event == HoldEvent::kLeft) {
    setpoint_clock_.Restart();  // the next set-point starts from rest: dt = 0
  }
}

SetpointResult DrivetrainManager::OnSetpoint(const WheelSetpoints& sp) {
  SetpointResult r;
  if (!Finite(sp)) return r;
  if (InFarFuture(sp.utime, last_tick_utime_)) {
    r.future = true;
    return r;
  }
  if (last_setpoint_utime_ >= 0 && sp.utime <= last_setpoint_utime_) return r;
  if (last_tick_utime_ >= 0 && sp.utime < last_tick_utime_ - TimeoutUs()) {
    r.stale = true;
    return r;
  }
  if (drives_held_) {
    // Fresh, so no set-point hold comes on top; the drives stay at zero until usable.
    last_setpoint_utime_ = sp.utime;
    r.drives_held = true;
    return r;
  }
  // The first set-point, and the first after a hold, start from rest: dt = 0.
  if (holding_) setpoint_clock_.Restart();
  const double dt_s = setpoint_clock_.Advance(sp.utime);
  last_setpoint_utime_ = sp.utime;
  if (holding_) {
    r.event = HoldEvent::kLeft;
    holding_ = false;
  }
  MotorCommand c;
  c.utime = sp.utime;
  c.seq = sp.seq;
  bool moving = false;
  for (int i = 0; i < kNumWheels; ++i) {
    const double target = sp.enable ? sp.speed_m_s[i] : 0.0;
    const double speed = shapers_[i].Step(target, dt_s);
    c.velocity_rad_s[i] = RimSpeedToMotor(speed, i, model_);
    moving = moving || speed != 0.0;
  }
  c.enable = sp.enable || moving;
  r.command = c;
  return r;
}

}  // namespace occ::drivetrain
