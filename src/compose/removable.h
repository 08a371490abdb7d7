// The measures the feedback's targets are judged on (docs/DESIGN.md §8), defined once for
// the tests, occ_compose_run, occ_feedback_results and the demo's summary: the removable
// part of the edge peak (above the common-mode floor) and the removable fight (above the
// fight-free reference's reading of the fight), both against the fight-free reference,
// the simulator alone following q_m in position from ground truth (sim::Drive::kExactPosition).
#pragma once

#include <optional>
#include <vector>

#include "compose/composition.h"
#include "sim/physics/measures.h"
#include "sim/physics/run.h"

namespace occ::compose {

// What a reading of the fight-free reference is compared with.
struct JudgeLimits {
  double noise_nm = 0.0;          // one motor's current noise at its extreme, 4 sigma
  double margin_nm = 0.0;         // CommonModeMargin
  double current_limit_nm = 0.0;  // the drives' current limit read as wheel torque
};

// One motor's current noise as wheel torque, one sigma: 5 mA x k_t x N x eta = 0.0115 N m.
double TorqueNoiseSigma(const RobotConfig& robot);

// How far above the fight-free reference a controlled edge may stay when only the common
// mode is left. Per side and tick max(|front|, |rear|) = |c| + |f|, so a fight adds at most
// itself: the default law leaves |front - rear| up to its deadband (margin_nm, 0.05 N m)
// untouched, i.e. f <= 0.025 N m, and the deadband covers that plus the PI's lag. The floor
// is the mean of four motors, the edge peak one motor's maximum: that motor's current noise
// adds up to its extreme over the window's thousands of ticks, about 4 sigma (0.046 N m).
// Together 0.096 N m.
double CommonModeMargin(const ComposeConfig& c);

// Noise, margin and current limit of `c`'s controllers and robot.
JudgeLimits LimitsOf(const ComposeConfig& c);

// Why a removable reduction is not defined at an edge.
enum class NotApplicable {
  kNo,
  kWithinMargin,  // the uncontrolled run rises less than the margin above the reference
  kCurrentLimit,  // the uncontrolled run is clipped by the current limit in the window
};
const char* ToString(NotApplicable why);

struct Removable {
  std::optional<double> reduction;  // 1 - (run - floor) / (uncontrolled - floor)
  NotApplicable why = NotApplicable::kNo;
};

// The removable part of the edge peak: floor = the reference's common-mode part. Not
// applicable where the uncontrolled run rises less than the margin above the floor, or
// where its absolute peak reaches the current limit within the noise (its edge peak is
// then the limit's, not the fight's).
Removable RemovablePeak(const sim::EdgeMeasures& run, const sim::EdgeMeasures& uncontrolled,
                        const sim::EdgeMeasures& reference, const JudgeLimits& limits);

// The removable fight: floor = the reference's fight. Not applicable where the
// uncontrolled fight rises less than the margin above it.
Removable RemovableFight(const sim::EdgeMeasures& run, const sim::EdgeMeasures& uncontrolled,
                         const sim::EdgeMeasures& reference, const JudgeLimits& limits);

// The §8 measures per corner edge of a drive of the simulator alone from ground truth on
// `c`'s simulated robot, track and options (an edge is empty where the run does not cover
// its window), with its slip and outcome.
struct ReferenceRun {
  std::vector<std::optional<sim::EdgeMeasures>> edges;
  double slip = 0.0;
  bool finished = false, stalled = false;
};
ReferenceRun RunReference(const ComposeConfig& c, sim::Drive drive, double max_time_s);

}  // namespace occ::compose
