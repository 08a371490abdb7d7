// Speed, acceleration and jerk limits on one wheel's set-point, with explicit dt.
#pragma once

namespace occ::drivetrain {

struct ShaperLimits {
  double max_speed_m_s = 0.10;
  double max_accel_m_s2 = 0.5;
  double max_jerk_m_s3 = 50.0;
};

// Follows a target speed with |speed| <= max_speed, |accel| <= max_accel and
// |d accel/dt| <= max_jerk. The acceleration is also bounded by the largest one that can
// still be brought to zero by the time the error is zero, so after a step from rest the
// output approaches the target without overshoot. A target that changes against the
// current acceleration can overshoot: the jerk limit wins over the target.
class SetpointShaper {
 public:
  explicit SetpointShaper(const ShaperLimits& limits) : limits_(limits) {}
  // Advances by dt_s (> 0) towards target_m_s and returns the new speed.
  double Step(double target_m_s, double dt_s);
  // Forces the state to `speed_m_s` at rest acceleration (hold, start-up).
  void Reset(double speed_m_s = 0.0);
  double speed_m_s() const { return speed_m_s_; }
  double accel_m_s2() const { return accel_m_s2_; }

 private:
  ShaperLimits limits_;
  double speed_m_s_ = 0.0;
  double accel_m_s2_ = 0.0;
};

}  // namespace occ::drivetrain
