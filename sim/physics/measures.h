// The measures of DESIGN.md §8 from recorded per-tick samples, so that tests, reports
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

// Edge window, edge peak and front/rear fight (DESIGN.md §8). Empty if the samples do
// not cover the window and its 50 mm baseline.
std::optional<EdgeMeasures> MeasureEdge(const std::vector<MeasureSample>& samples,
                                        const EdgeFeature& edge);

// 1 - controlled / uncontrolled (both edge peaks or both fights).
double Reduction(double controlled, double uncontrolled);

// Slip by the thesis' Table D.1 method: output distance = motor angle travelled / gear
// ratio * r, averaged over the motors, against the real wheel-centre path length.
double Slip(const std::array<double, 4>& motor_travel_rad, double gear_ratio, double wheel_radius_m,
            double real_distance_m);

}  // namespace occ::sim
