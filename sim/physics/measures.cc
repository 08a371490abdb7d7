#include "sim/physics/measures.h"

#include <algorithm>
#include <cmath>

namespace occ::sim {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  if (v.size() % 2 == 1) return v[mid];
  const double upper = v[mid];
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + mid));
}

double FrontMinusRear(const MeasureSample& s) {
  return 0.5 * (0.5 * (s.wheel_torque_nm[0] + s.wheel_torque_nm[1]) -
                0.5 * (s.wheel_torque_nm[2] + s.wheel_torque_nm[3]));
}

double FrontPlusRear(const MeasureSample& s) {
  return 0.25 * (s.wheel_torque_nm[0] + s.wheel_torque_nm[1] + s.wheel_torque_nm[2] +
                 s.wheel_torque_nm[3]);
}

}  // namespace

std::optional<EdgeMeasures> MeasureEdge(const std::vector<MeasureSample>& samples,
                                        const EdgeFeature& edge) {
  const double lead_start = edge.begin_s_m - kEdgeMargin_m;
  const double trail_end = edge.end_s_m + kEdgeMargin_m;
  const double baseline_start = lead_start - kBaselineTravel_m;
  size_t begin = samples.size(), end = samples.size();
  for (size_t k = 0; k < samples.size(); ++k) {
    if (begin == samples.size() && samples[k].s_lead_m >= lead_start) begin = k;
    if (begin != samples.size() && samples[k].s_trail_m > trail_end) {
      end = k;
      break;
    }
  }
  if (begin == samples.size() || end == samples.size() || begin == 0) return std::nullopt;
  if (samples.front().s_lead_m > baseline_start) return std::nullopt;
  std::array<std::vector<double>, 4> base_abs;
  std::vector<double> base_fight, base_common;
  for (size_t k = 0; k < begin; ++k) {
    if (samples[k].s_lead_m < baseline_start) continue;
    for (int m = 0; m < 4; ++m) base_abs[m].push_back(std::abs(samples[k].wheel_torque_nm[m]));
    base_fight.push_back(std::abs(FrontMinusRear(samples[k])));
    base_common.push_back(std::abs(FrontPlusRear(samples[k])));
  }
  if (base_fight.empty()) return std::nullopt;
  EdgeMeasures e;
  e.window_begin = begin;
  e.window_end = end;
  e.window_begin_time_s = samples[begin].time_s;
  e.window_end_time_s = samples[end - 1].time_s;
  std::array<double, 4> peak{};
  for (size_t k = begin; k < end; ++k) {
    for (int m = 0; m < 4; ++m)
      peak[m] = std::max(peak[m], std::abs(samples[k].wheel_torque_nm[m]));
    e.fight_abs_nm = std::max(e.fight_abs_nm, std::abs(FrontMinusRear(samples[k])));
    e.common_abs_nm = std::max(e.common_abs_nm, std::abs(FrontPlusRear(samples[k])));
  }
  e.edge_peak_nm = -1e300;
  for (int m = 0; m < 4; ++m) {
    e.peak_abs_nm = std::max(e.peak_abs_nm, peak[m]);
    const double added = peak[m] - Median(base_abs[m]);
    if (added > e.edge_peak_nm) {
      e.edge_peak_nm = added;
      e.peak_motor = m;
    }
  }
  e.fight_nm = e.fight_abs_nm - Median(base_fight);
  e.common_nm = e.common_abs_nm - Median(base_common);
  return e;
}

double Reduction(double controlled, double uncontrolled) {
  return uncontrolled != 0.0 ? 1.0 - controlled / uncontrolled : 0.0;
}

std::optional<double> RemovableReduction(double controlled, double uncontrolled, double floor_nm,
                                         double min_removable_nm) {
  const double removable = uncontrolled - floor_nm;
  if (!(removable > min_removable_nm)) return std::nullopt;
  return 1.0 - (controlled - floor_nm) / removable;
}

double Slip(const std::array<double, 4>& wheel_travel_rad, double wheel_radius_m,
            double real_distance_m) {
  double out = 0.0;
  for (double t : wheel_travel_rad) out += 0.25 * std::abs(t) * wheel_radius_m;
  return (out - real_distance_m) / real_distance_m;
}

}  // namespace occ::sim
