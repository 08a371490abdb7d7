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
//  - kDefault: per side, e = τ_front − τ_rear after load compensation (rotor
//    acceleration torque removed, 20 Hz low-pass), deadband `margin`, PI with
//    anti-windup on a speed *ratio* d (so the law is the same at every speed and
//    backwards). d > 0: the rear must turn faster than the front, so the front is the
//    follower and is slowed to (1 − d)·v; d < 0: the rear is slowed to (1 + d)·v.
//    The follower is always slowed, never sped up: no speed exceeds the plan and
//    none is unbounded, on convex edges too (DESIGN.md §2, "symmetric lead").
// Pure: no clock, no LCM; dt comes from the caller (message timestamps).
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace occ::feedback {

enum class Mode { kThesis, kDefault };

struct Config {
  Mode mode = Mode::kDefault;
  // thesis mode (App. C.2), wheel units
  double thesis_margin_nm = 0.3;
  double thesis_delta_vel_m_s_per_nm = 0.002;
  // default mode
  double kp_per_nm = 0.15;                 // ratio per N m of side torque difference
  double ki_per_nm_s = 3.0;                // ratio per N m s
  double margin_nm = 0.05;                 // deadband on |e| (calibrated: torque noise floor)
  double max_ratio = 0.9;                  // |d| ≤ max_ratio: the follower keeps ≥ 10 % speed
  double max_ratio_rate_per_s = 20.0;      // |dd/dt| limit
  double filter_hz = 20.0;                 // low-pass of the compensated torques
  double rotor_inertia_wheel_kg_m2 = 0.0;  // J_m · N² seen at the wheel (from robot file)
  double wheel_radius_m = 0.03;
  double min_speed_m_s = 1e-4;     // below this |v_plan| the controller rests (no direction)
  double stale_timeout_s = 0.020;  // wheel state older than this → pass through
};

struct WheelState {
  int64_t utime = 0;
  int64_t seq = -1;
  std::array<double, 4> speed_m_s{};  // rim speed relative to the body, + = forward
  std::array<double, 4> torque_nm{};  // wheel torque from current, + = forward
  std::array<bool, 4> valid{true, true, true, true};
};

struct Speeds {
  int64_t utime = 0;
  int64_t seq = -1;
  std::array<double, 4> speed_m_s{};
  bool enable = true;
};

struct Status {
  bool active = false;
  int leader = 0;                 // 0 = front pair leads, 1 = rear pair leads
  double torque_diff_nm = 0.0;    // mean over sides of compensated τ_front − τ_rear
  double correction_m_s = 0.0;    // speed removed from the follower (mean over sides, ≤ 0)
  std::array<double, 2> ratio{};  // d per side (left, right)
  std::string reason;             // why inactive: "", "stale", "non-finite", "resting"
};

class FeedbackController {
 public:
  explicit FeedbackController(const Config& config);

  // Latest wheel state (its own clock tick). Returns false if rejected (non-finite).
  bool OnWheelState(const WheelState& state);
  // Set-points in → set-points out, for the tick of `in`. dt from utimes.
  Speeds Step(const Speeds& in, Status* status);

  const Config& config() const { return config_; }
  void Reset();

 private:
  Speeds StepThesis(const Speeds& in, Status* status) const;
  Speeds StepDefault(const Speeds& in, double dt_s, Status* status);
  void FilterTorques(const WheelState& state);

  Config config_;
  WheelState last_state_;
  bool have_state_ = false;
  std::array<double, 4> filtered_torque_nm_{};
  std::array<double, 4> previous_speed_m_s_{};
  int64_t previous_state_utime_ = -1;
  std::array<double, 2> integral_{};  // per side, ratio units
  std::array<double, 2> ratio_{};     // per side, after rate limit
  int64_t previous_step_utime_ = -1;
};

}  // namespace occ::feedback
