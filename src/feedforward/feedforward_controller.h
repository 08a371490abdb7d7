// Feedforward over announced obstacles (thesis ch. 3, App. C.1; docs/DESIGN.md §2).
//
// Pass-through until an obstacle is announced. Then, by the leading wheel pair's travel
// measured from the encoders, the wheel pair whose motors must turn faster keeps the
// planned speed and the other gets it times the geometric motor ratio q_m, so that no
// set-point exceeds the plan and none is unbounded. An electronic cam corrects the
// follower against the rotation the profile predicts for the leader's. Back to
// pass-through once the trailing pair has passed the last corner feature.
//
// Frames: everything inside is "kinematic": the kinematic front pair is the one ahead
// in the direction of travel toward the obstacle (the physical rear pair when the
// announcement says direction -1), speeds and angles positive toward the obstacle.
// Pure: no clock, no LCM; dt comes from the plans' utimes, and the wheel state is used
// only within stale_timeout_s of the plan. Never throws.
//
// Revisions (Obstacle::revises): one obstacle is crossed at a time. Its id is the seq of
// the announcement that started it; every accepted correction adds its own seq, and a
// later correction or cancel from the same source may name any of them (the original or
// any accepted correction). A cancel ends the crossing; a correction replaces it (re-armed
// at the next usable wheel state if the old one was armed, its distance counted from
// then). Either way the set-points move from the last commanded ones to the new target
// (the plan, or the new crossing's) linearly over smoothing_s ("handover"): per tick and
// wheel the normalised set-point changes by at most dt / smoothing_s times the gap at the
// start, plus the target's own change. With smoothing_s = 0 they step.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/stage_types.h"
#include "common/tick_clock.h"
#include "kinematics/closed_forms.h"
#include "kinematics/configuration.h"

namespace occ::ff {

enum class Mode { kExact, kThesisTime, kThesisTravel };
const char* ToString(Mode mode);

struct FeedforwardConfig {
  Mode mode = Mode::kExact;
  double wheel_radius_m = 0.030;    // robot file
  double wheel_distance_m = 0.050;  // robot file
  double table_step_m = 1e-4;       // configuration table step of the front centre
  double cam_gain_per_s = 5.0;      // follower speed correction per metre of cam error
  double cam_max_fraction = 0.2;    // |correction| <= this * |planned speed|
  double smoothing_s = 0.010;       // set-point steps (concave kinks) are blended over this
  double step_threshold = 0.02;     // per-tick change of a normalised set-point that is a step
  double max_plan_speed_m_s = 0.5;  // plans beyond this (or non-finite) are rejected
  double max_distance_m = 2.0;      // announcements farther ahead are rejected
  // An announced profile's table: at most this many rows (50 000: 5 m of path at 0.1 mm,
  // built in ~15 ms); longer ones are refused. Its SPEC: at most kMaxSpecChars.
  int64_t max_table_rows = 50000;
  double abort_backoff_m = 0.2;    // cancel if the robot backs off this far from the start
  double thesis_max_ratio = 3.0;   // thesis modes: follower <= this * leader (eq. 3.2 -> inf)
  double stale_timeout_s = 0.020;  // wheel state older than the plan by more -> unusable
  double max_step_s = 0.05;        // upper bound on one plan's dt (a gap in the plans)
};

inline constexpr size_t kMaxSpecChars = 4096;

struct Obstacle {
  std::string source;
  std::string kind;  // concave, convex, iprofile, step, spec; cancel (with revises)
  double gamma_deg = 0.0;
  double size_m = 0.0;  // I-profile thickness or step height (negative: step down)
  std::string spec;
  double distance_m = 0.0;  // leading wheel travel from now until the edge begins
  int direction = 1;        // +1 forward, -1 backward
  int64_t seq = 0;          // the sender's own counter (obstacle_t.seq)
  bool revises = false;     // true: corrects or (kind cancel) withdraws the active crossing
  int64_t revises_seq = 0;  // ... that this source announced (or corrected) with this seq
};

struct Status {
  std::string mode;
  bool active = false;
  // idle, approach, crossing (exact); approach, phase N (thesis); aborted (one tick);
  // cancelled (while returning to the plan, at least one tick); corrected (first tick).
  std::string phase = "idle";
  int leader = 0;          // 0 = physical front pair leads, 1 = rear pair
  double s_front_m = 0.0;  // physical front centre, s along the profile (0 = edge start)
  double s_rear_m = 0.0;
  double q_motor = 1.0;          // commanded physical rear / front motor speed ratio
  double q_motor_profile = 1.0;  // the profile's q_m (physical rear / front) at s
  double cam_error_m = 0.0;      // follower rotation minus predicted, times r
};

struct Output {
  WheelSetpoints speeds;
  Status status;
  bool plan_rejected = false;   // non-finite or beyond max_plan_speed: zero, disabled
  bool state_unusable = false;  // missing or invalid wheel state: plan passed through
  bool state_stale = false;     // crossing, and no wheel state within stale_timeout_s
};

class FeedforwardController {
 public:
  explicit FeedforwardController(const FeedforwardConfig& config);

  // Validates an announcement and prepares its table. Returns "" if accepted, else the
  // reason (unknown kind, angle out of range, non-finite numbers, a profile that cannot
  // be crossed, one already active, a kind the thesis modes do not cover). With revises:
  // a cancel or correction of the active crossing (see the top), refused if it names no
  // active announcement of its source, changes the direction or fails the checks above;
  // a refused correction leaves the crossing as it was.
  std::string Announce(const Obstacle& obstacle);
  // The checks of Announce on the obstacle's own numbers and profile only: no state is
  // read or changed (a sender validating a correction without the active crossing).
  std::string Check(const Obstacle& obstacle) const;
  // The wheel state of a tick; the next Step() uses the newest one given.
  void OnWheelState(const WheelState& state) { state_ = state; }
  // One plan: dt from the previous plan's utime (common/tick_clock.h), the newest wheel
  // state if it is within stale_timeout_s of the plan. The output carries the plan's seq
  // and utime.
  Output Step(const WheelSetpoints& plan);
  // One tick with the state and dt given: `state` is null when no usable wheel state is
  // available.
  Output Step(const WheelSetpoints& plan, const WheelState* state, double dt_s);

  bool active() const { return crossing_.has_value(); }
  const FeedforwardConfig& config() const { return config_; }
  // Profile SPEC an announcement stands for ("" if the kind is unknown).
  static std::string SpecOf(const Obstacle& obstacle);

 private:
  struct Crossing {
    Obstacle obstacle;
    std::vector<int64_t> seqs;  // the announcement's seq, then each accepted correction's
    kin::ConfigurationTable table;
    kin::thesis::Edge edge = kin::thesis::Edge::kConcave;
    double gamma_rad = 0.0;
    double thickness_m = 0.0;
    bool armed = false;
    double offset_front_rad = 0.0;  // table angle minus measured (kinematic) angle
    double offset_rear_rad = 0.0;
    double s_front_m = 0.0;  // kinematic front, estimated from the leader's encoders
    bool front_leads = true;
    // Set-point blending (normalised kinematic front, rear).
    std::array<double, 2> last_norm{1.0, 1.0};
    std::array<double, 2> blend{0.0, 0.0};
    std::array<double, 2> blend_rate{0.0, 0.0};
    bool seed_blend = false;  // a handover covers the first tick: no kink blend from 1.0
    // Thesis modes.
    bool thesis_started = false;
    double thesis_t_s = 0.0;
    double thesis_x_m = 0.0;
    double thesis_v_m_s = 0.0;
    bool thesis_front_leads = true;
    double last_psi_front = 0.0, last_psi_rear = 0.0;
    double start_psi_front = 0.0;
  };
  // From the last commanded set-points to the target, per physical wheel, normalised by
  // the wheel's plan: target + offset, |offset| falling by rate per second.
  struct Handover {
    std::array<double, 4> start{1.0, 1.0, 1.0, 1.0};
    std::array<double, 4> offset{};
    std::array<double, 4> rate{};
    bool started = false;
    bool cancel = false;  // returning to the plan after a cancel: phase "cancelled"
  };
  struct Track {  // where the robot is on the table this tick
    kin::Configuration c;
    double psi_front = 0.0, psi_rear = 0.0;  // measured kinematic angles
    double cam_error_m = 0.0;
  };

  std::string Validate(const Obstacle& o) const;
  std::string Prepare(const Obstacle& o, Crossing* x) const;
  std::string AnnounceNew(const Obstacle& o);
  std::string Cancel(const Obstacle& o);
  std::string Correct(const Obstacle& o);
  std::string Unknown(const Obstacle& o, const char* what) const;
  bool Names(const Obstacle& o) const;
  void StartHandover(bool cancel);
  void ApplyHandover(const WheelSetpoints& plan, double dt_s, Output* out);
  void Remember(const WheelSetpoints& plan, const Output& out);
  Output Regime(const WheelSetpoints& plan, const WheelState* state, double dt_s);
  const WheelState* FreshState(int64_t plan_utime) const;
  Track Locate(Crossing& x, const WheelState& state) const;
  double Invert(const kin::ConfigurationTable& t, bool front_column, double psi,
                double s_guess) const;
  std::array<double, 2> Blend(Crossing& x, std::array<double, 2> norm, double dt_s) const;
  Output Exact(Crossing& x, const Track& tr, const WheelSetpoints& plan, double dt_s);
  Output Thesis(Crossing& x, const Track& tr, const WheelSetpoints& plan, double dt_s);
  Output PassThrough(const WheelSetpoints& plan, const std::string& phase) const;
  void FillStatus(const Crossing& x, const Track& tr, Status* s) const;

  FeedforwardConfig config_;
  std::optional<Crossing> crossing_;
  std::optional<Handover> handover_;
  std::array<double, 4> last_norm_{1.0, 1.0, 1.0, 1.0};  // last command / plan, per wheel
  std::string note_;                 // "corrected": the phase of the next output
  std::optional<WheelState> state_;  // newest wheel state given
  TickClock clock_{config_.max_step_s};
};

}  // namespace occ::ff
