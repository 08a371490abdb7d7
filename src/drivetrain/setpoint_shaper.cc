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
  const double jerk_step = limits_.max_jerk_m_s3 * dt_s;
  if (std::abs(error) < 1e-12 && std::abs(accel_m_s2_) <= jerk_step) {
    Reset(target);
    return speed_m_s_;
  }
  // Largest acceleration a towards the target that still lets the acceleration ramp
  // down to zero at the jerk limit before the error is used up:
  //   a * dt + a^2 / (2 j) <= |error|.
  // Choosing it keeps a - j*dt feasible at the next step, so the jerk clamp below never
  // forces an overshoot after a step from rest.
  const double j = limits_.max_jerk_m_s3;
  const double reach = j * (-dt_s + std::sqrt(dt_s * dt_s + 2.0 * std::abs(error) / j));
  const double wanted = std::copysign(std::min(limits_.max_accel_m_s2, reach), error);
  accel_m_s2_ = std::clamp(wanted, accel_m_s2_ - jerk_step, accel_m_s2_ + jerk_step);
  accel_m_s2_ = std::clamp(accel_m_s2_, -limits_.max_accel_m_s2, limits_.max_accel_m_s2);
  speed_m_s_ += accel_m_s2_ * dt_s;
  return speed_m_s_;
}

}  // namespace occ::drivetrain
