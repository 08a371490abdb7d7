// Front/rear torque-comparison feedback (thesis ch. 4, App. C.2, and beyond it).
//
// When a rigid robot's front and rear wheels are held at speeds that the geometry
// does not allow, one pair pushes the other: its torque rises while the other's
// falls. The controller reads that difference per side (FL vs RL, FR vs RR) and
// slows the pair that must turn slower (the follower), so the fight dies out.
//
// Two laws:
//  - kThesis: App. C.2 in wheel units: dτ = (τ_FL + τ_FR) − (τ_RR + τ_RL); if
//    |dτ| > margin, v_rear += delta_vel · dτ. Rear pair only, proportional, no memory.
//  - kDefault: per side, e = (τ_front − τ_rear)·sign(v) after load compensation (rotor
//    acceleration torque removed, 20 Hz low-pass), deadband `margin`, then a PI law
//    with anti-windup and a rate limit whose output u [m/s] is a speed *difference*:
//    the commanded front-minus-rear speed becomes (v_f − v_r) − u. The drivetrain is a
//    spring between the pairs: e ≈ k/r · ∫(speed mismatch) dt (k = 40 N m/rad, r = 30 mm:
//    1.33 N m per mm of mismatched travel), so e measures the wind-up and its rate is
//    the mismatch. In speed units the loop gain is k/r · kp whatever the drive speed
//    (a gain on the speed ratio would make the loop 4x slower at 5 mm/s than at 20);
//    P on e is P on the wind-up, I on e removes the wind-up a ramp of the needed speed
//    difference would leave (convex apex: the follower goes from full speed to rest and
//    back within about 10 mm of travel).
//    Symmetric lead: after the correction, the pair that must turn faster keeps the
//    larger input speed and the other is slowed, never below zero: no speed exceeds
//    the input's and none is unbounded, on convex edges too (docs/DESIGN.md §2). On top of
//    feedforward the input already carries the geometric ratio and u trims it.
// Pure: no clock, no LCM; dt comes from the caller (message timestamps).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "common/stage_types.h"
#include "common/tick_clock.h"

namespace occ::feedback {

enum class Mode { kThesis, kDefault };

struct Config {
  Mode mode = Mode::kDefault;
  // thesis mode (App. C.2), wheel units
  double thesis_margin_nm = 0.3;
  double thesis_delta_vel_m_s_per_nm = 0.002;
  // default mode
  double kp_m_s_per_nm = 0.02;   // speed difference per N m of side torque difference
  double ki_m_s_per_nm_s = 0.8;  // speed difference per N m s
  double margin_nm = 0.05;       // deadband on |e| (calibrated: torque noise floor)
  double max_slowdown = 1.15;    // follower ≥ (1 − this) · lead: may unwind backwards
  double max_rate_m_s2 = 0.5;    // |du/dt| limit (the drivetrain's acceleration limit)
  double filter_hz = 20.0;       // low-pass of the compensated torques
  double rotor_inertia_wheel_kg_m2 = 0.0;  // J_m · N² seen at the wheel (from robot file)
  double wheel_radius_m = 0.03;
  double min_speed_m_s = 1e-4;     // below this |v_plan| the controller rests (no direction)
  double stale_timeout_s = 0.020;  // wheel state older than this → pass through
};

struct Status {
  bool active = false;
  int leader = 0;               // 0 = front pair leads, 1 = rear pair leads
  double torque_diff_nm = 0.0;  // mean over sides of compensated τ_front − τ_rear
  double correction_m_s = 0.0;  // speed added to the corrected wheels (mean over sides)
  std::array<double, 2> correction_side_m_s{};  // u per side (left, right), + = front slowed
  std::string reason;  // why inactive: "", "stale", "non-finite", "resting"
};

class FeedbackController {
 public:
  explicit FeedbackController(const Config& config);

  // Latest wheel state (its own clock tick). Returns false if rejected (non-finite).
  bool OnWheelState(const WheelState& state);
  // Set-points in → set-points out, for the tick of `in`. dt from utimes.
  WheelSetpoints Step(const WheelSetpoints& in, Status* status);

  const Config& config() const { return config_; }
  void Reset();

 private:
  WheelSetpoints StepThesis(const WheelSetpoints& in, Status* status) const;
  WheelSetpoints StepDefault(const WheelSetpoints& in, double dt_s, Status* status);
  double CorrectSide(int side, double e_nm, double lead_m_s, double diff_m_s, double dt_s);
  void FilterTorques(const WheelState& state);

  Config config_;
  WheelState last_state_;
  bool have_state_ = false;
  std::array<double, 4> filtered_torque_nm_{};
  std::array<double, 4> previous_speed_m_s_{};
  int64_t previous_state_utime_ = -1;
  std::array<double, 2> integral_{};    // per side [m/s]
  std::array<double, 2> correction_{};  // u per side after the rate limit [m/s]
  TickClock step_clock_{0.1};           // dt of the set-points, at most 0.1 s
};

}  // namespace occ::feedback
