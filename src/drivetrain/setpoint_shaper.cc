#include "drivetrain/setpoint_shaper.h"

#include <algorithm>
#include <cmath>

namespace occ::drivetrain {

void SetpointShaper::Reset(double speed_m_s) {
  speed_m_s_ = speed_m_s;
  accel_m_s2_ = 0.0;
}

double SetpointShaper::Step(double target_m_s, double dt_s) {
  if (!(dt_s > 0.0)) return speed_m_s_;
  const double target = std::clamp(target_m_s, -limits_.max_speed_m_s, limits_.max_speed_m_s);
  const double error = target - speed_m_s_;
  // Acceleration that would close the error this step, within the limits.
  double wanted = std::clamp(error / dt_s, -limits_.max_accel_m_s2, limits_.max_accel_m_s2);
  const double braking = std::sqrt(2.0 * limits_.max_jerk_m_s3 * std::abs(error));
  wanted = std::clamp(wanted, -braking, braking);
  const double jerk_step = limits_.max_jerk_m_s3 * dt_s;
  accel_m_s2_ += std::clamp(wanted - accel_m_s2_, -jerk_step, jerk_step);
  const double next = speed_m_s_ + accel_m_s2_ * dt_s;
  // Landing on or past the target ends the manoeuvre there.
  if ((target - speed_m_s_) * (target - next) <= 0.0) {
    speed_m_s_ = target;
    accel_m_s2_ = 0.0;
    return speed_m_s_;
  }
  speed_m_s_ = next;
  return speed_m_s_;
}

}  // namespace occ::drivetrain
