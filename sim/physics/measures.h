// The measures of docs/DESIGN.md §8 from recorded per-tick samples, so that tests, reports
// and the demo compute them one way. Input is what a log holds (wheel torques from the
// motor controllers, leading/trailing wheel-centre arc length from ground truth or an
// estimate), never simulator internals.
#pragma once

#include <array>
#include <optional>
#include <vector>

namespace occ::sim {

struct MeasureSample {
  double time_s = 0.0;
  std::array<double, 4> wheel_torque_nm{};  // FL, FR, RR, RL, positive = forward
  double s_lead_m = 0.0;                    // leading wheel centre on the path (forward-increasing)
  double s_trail_m = 0.0;                   // trailing wheel centre
};

// One edge's corner features on the path: [begin, end] (a kink has begin == end).
struct EdgeFeature {
  double begin_s_m = 0.0;
  double end_s_m = 0.0;
};

inline constexpr double kEdgeMargin_m = 0.020;      // travel added on each side of the window
inline constexpr double kBaselineTravel_m = 0.050;  // straight plate before the window

struct EdgeMeasures {
  size_t window_begin = 0, window_end = 0;  // sample indices [begin, end)
  double window_begin_time_s = 0.0, window_end_time_s = 0.0;
  double peak_abs_nm = 0.0;   // max over window and motors of |torque|
  double edge_peak_nm = 0.0;  // max over motors of (max |torque| - baseline median |torque|)
  int peak_motor = 0;
  double fight_abs_nm = 0.0;   // max over the window of |(front - rear) / 2|
  double fight_nm = 0.0;       // that minus its baseline median
  double common_abs_nm = 0.0;  // max over the window of |(front + rear) / 2|
  double common_nm = 0.0;      // that minus its baseline median
};

// Edge window, edge peak and front/rear fight (docs/DESIGN.md §8). Empty if the samples do
// not cover the window and its 50 mm baseline.
std::optional<EdgeMeasures> MeasureEdge(const std::vector<MeasureSample>& samples,
                                        const EdgeFeature& edge);

// 1 - controlled / uncontrolled (both edge peaks or both fights).
double Reduction(double controlled, double uncontrolled);

// The common-mode part of an edge peak (docs/DESIGN.md §6) is EdgeMeasures::common_nm: the
// edge-peak measure of the mean wheel torque c = (front + rear) / 2 (both sides). Per side
// and tick, with f = (front - rear) / 2 the fight, max(|front|, |rear|) = |c| + |f|: a speed
// ratio moves f; c is the load the edge adds when the pairs share it equally
// (tau_front = tau_rear = Q / (|j_front| + |j_rear|) for the generalised load Q and the
// motor Jacobians j = dpsi/dsigma, the split that minimises the larger torque). The
// common-mode floor of an edge is the common_nm of a run whose pairs do not fight there:
// the q_m drive followed in position from ground truth (Drive::kExactPosition, run.h),
// same track, orientation, robot and seed. An edge peak can come down to that floor, not
// below it, whatever the speed ratio.

// Reduction of the part of the edge peak that a speed ratio can remove:
// 1 - (controlled - floor) / (uncontrolled - floor). Empty where the uncontrolled run
// rises less than `min_removable_nm` above the floor (nothing to remove beyond the
// measure's own noise; the ratio is then noise over noise).
std::optional<double> RemovableReduction(double controlled, double uncontrolled, double floor_nm,
                                         double min_removable_nm);

// Slip by the thesis' Table D.1 method: output distance = wheel angle travelled (from the
// motor travel, drivetrain::MotorTravelToWheel) * r, averaged over the motors, against the
// real wheel-centre path length.
double Slip(const std::array<double, 4>& wheel_travel_rad, double wheel_radius_m,
            double real_distance_m);

}  // namespace occ::sim
