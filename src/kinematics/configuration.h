// Rigid-robot configuration on an offset path: for a front wheel-centre position
// s_front, the rear position with |p(s_front) - p(s_rear)| = a, the body pitch and
// the speed ratios (docs/DESIGN.md §2).
#pragma once

#include <vector>

#include "kinematics/profile.h"

namespace occ::kin {

struct Configuration {
  double s_front_m = 0.0;
  double s_rear_m = 0.0;
  double pitch_rad = 0.0;        // body angle: direction rear -> front wheel centre, from +x,
                                 // unwrapped (continuous along the table, may leave [-pi, pi])
  double q_centre = 1.0;         // ds_rear / ds_front (thesis' ratio)
  double q_motor = 1.0;          // (ds_rear/r + dθ) / (ds_front/r + dθ): body-mounted encoders
  double dpitch_ds_front = 0.0;  // dθ/ds_front [rad/m]
  // Motor (encoder) angles, wheel relative to body, up to a constant: s/r + θ for the
  // front and the rear wheel. Differences between rows are what the encoders measure.
  double motor_front_rad = 0.0;
  double motor_rear_rad = 0.0;
};

// A table of configurations along s_front at a fixed step, followed continuously
// from the rear wheel's start on the first plate. Throws ProfileError (naming the
// profile and position) where the configuration folds: the front would have to
// back up to keep both wheels on the steel.
class ConfigurationTable {
 public:
  // From s_front = s_begin to s_end (defaults: from 0 until the rear wheel has
  // passed the last corner feature), rows at s_begin + i*step, the last one >= s_end.
  // The root is always followed from the first plate (s <= 0), also when s_begin > 0.
  // Cost: ~0.3 µs per row (reference triangle, 0.1 mm, front -0.1 m .. past: 2.1 ms).
  static ConfigurationTable Build(const OffsetPath& path, double wheel_distance_m, double step_m);
  static ConfigurationTable Build(const OffsetPath& path, double wheel_distance_m, double step_m,
                                  double s_begin_m, double s_end_m);

  // Linear interpolation inside the table; outside it, the straight-plate values.
  // O(1): the row index follows from the fixed step.
  Configuration At(double s_front_m) const;
  // Inverse: the front position whose rear position is s_rear (binary search; where
  // the rear moves backwards somewhere, the first front position that reaches it).
  double FrontForRear(double s_rear_m) const;
  const std::vector<Configuration>& rows() const { return rows_; }
  double step_m() const { return step_m_; }
  double wheel_radius_m() const { return radius_m_; }

 private:
  std::vector<Configuration> rows_;
  double step_m_ = 0.0;
  double radius_m_ = 0.0;
  bool rear_monotonic_ = true;
};

}  // namespace occ::kin
