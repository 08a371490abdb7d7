#include "kinematics/configuration.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace occ::kin {
namespace {

using Vec = Eigen::Vector2d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRiseTol_m = 1e-12;  // G may not grow by more than this while scanning
constexpr size_t kMaxRows = 20'000'000;

double Cross(const Vec& a, const Vec& b) { return a.x() * b.y() - a.y() * b.x(); }

std::string Mm(double s_m) {
  std::ostringstream o;
  o.precision(6);
  o << s_m * 1e3 << " mm";
  return o.str();
}

// Follows the rear wheel-centre root of |p(s_front) - p(s_rear)| = a along the path.
class RearTracker {
 public:
  RearTracker(const OffsetPath& path, double a, double scan_step_m)
      : path_(path), a_(a), scan_(scan_step_m) {}

  // The rear position for s_front, continuing from the previous root `s_rear`.
  // Throws ProfileError on a fold (the followed root vanishes).
  double Next(double s_front, double s_rear) {
    path_.Evaluate(s_front, &hint_f_, &p_f_, &t_f_);
    const double g0 = G(s_rear);
    if (g0 == 0.0) return s_rear;
    // G decreases along s near the followed root (the rear tangent points toward
    // the front); scan away from it in the direction of the sign change.
    const double dir = g0 > 0 ? 1.0 : -1.0;
    double s_prev = s_rear, g_prev = g0;
    const int max_k = static_cast<int>(std::ceil(4.0 * a_ / scan_)) + 2;
    for (int k = 1;; ++k) {
      if (k > max_k) Fold(s_front, s_rear);
      double s = s_rear + dir * k * scan_;
      if (dir > 0 && s > s_front) s = s_front;
      const double g = G(s);
      if (g == 0.0) return s;
      if ((dir > 0 && g < 0.0) || (dir < 0 && g > 0.0)) {
        // Bracket [lo, hi] with G(lo) > 0 > G(hi).
        return dir > 0 ? Refine(s_prev, g_prev, s, g) : Refine(s, g, s_prev, g_prev);
      }
      if (dir * (g - g_prev) > kRiseTol_m) Fold(s_front, s_rear);
      s_prev = s;
      g_prev = g;
    }
  }

  // Position and tangent of the last evaluation at the root (valid after Next).
  void RearAt(double s_rear, Vec* p, Vec* t) { path_.Evaluate(s_rear, &hint_b_, p, t); }
  const Vec& front_point() const { return p_f_; }
  const Vec& front_tangent() const { return t_f_; }

 private:
  double G(double s) {
    Vec p, t;
    path_.Evaluate(s, &hint_b_, &p, &t);
    return (p_f_ - p).norm() - a_;
  }

  // Safeguarded Newton on [lo, hi] with G(lo) > 0 > G(hi), from the secant point.
  double Refine(double lo, double g_lo, double hi, double g_hi) {
    double s = lo + (hi - lo) * g_lo / (g_lo - g_hi);
    for (int i = 0; i < 100; ++i) {
      Vec p, t;
      path_.Evaluate(s, &hint_b_, &p, &t);
      const Vec d = p_f_ - p;
      const double dist = d.norm();
      const double g = dist - a_;
      if (g == 0.0) return s;
      (g > 0 ? lo : hi) = s;
      const double dg = -t.dot(d) / dist;
      double s_new = dg != 0.0 ? s - g / dg : 0.5 * (lo + hi);
      const bool inside = (s_new - lo) * (s_new - hi) < 0.0;
      if (!inside) s_new = 0.5 * (lo + hi);
      if (s_new == s || std::abs(hi - lo) < 1e-15) return s_new;
      s = s_new;
    }
    return s;
  }

  [[noreturn]] void Fold(double s_front, double s_rear) const {
    throw ProfileError("profile '" + path_.name() + "': the configuration folds at s_front = " +
                       Mm(s_front) + " (rear wheel at s = " + Mm(s_rear) +
                       "): to keep both wheels on the steel the front would have to back up, so "
                       "a rigid robot cannot cross it forward");
  }

  const OffsetPath& path_;
  double a_;
  double scan_;
  int hint_f_ = 0;
  int hint_b_ = 0;
  Vec p_f_, t_f_;
};

// Ratios from the two centres and tangents (docs/DESIGN.md §2), written so that c_b -> 0
// (rear tangent perpendicular to the body, q_c -> infinity) keeps q_m finite.
Configuration Evaluate(double s_f, double s_b, const Vec& p_f, const Vec& t_f, const Vec& p_b,
                       const Vec& t_b, double a, double r) {
  const Vec u = (p_f - p_b) / (p_f - p_b).norm();
  const double c_f = t_f.dot(u), c_b = t_b.dot(u);
  const double x_f = Cross(u, t_f), x_b = Cross(u, t_b);
  const double rot = (x_f * c_b - c_f * x_b) / a;  // dθ/ds_f * c_b
  Configuration c;
  c.s_front_m = s_f;
  c.s_rear_m = s_b;
  c.pitch_rad = std::atan2(u.y(), u.x());
  c.q_centre = c_f / c_b;
  c.dpitch_ds_front = rot / c_b;
  c.q_motor = (c_f + r * rot) / (c_b + r * rot);
  return c;
}

double Unwrap(double angle, double previous) {
  while (angle - previous > kPi) angle -= 2 * kPi;
  while (angle - previous < -kPi) angle += 2 * kPi;
  return angle;
}

}  // namespace

ConfigurationTable ConfigurationTable::Build(const OffsetPath& path, double wheel_distance_m,
                                             double step_m) {
  return Build(path, wheel_distance_m, step_m, 0.0, std::nan(""));
}

ConfigurationTable ConfigurationTable::Build(const OffsetPath& path, double wheel_distance_m,
                                             double step_m, double s_begin_m, double s_end_m) {
  const double a = wheel_distance_m, h = step_m, r = path.radius_m();
  const bool until_rear_passed = std::isnan(s_end_m);
  const std::string who = "profile '" + path.name() + "': ";
  if (!(a > 0.0) || !std::isfinite(a)) throw ProfileError(who + "wheel distance must be > 0");
  if (!(h > 0.0) || !std::isfinite(h)) throw ProfileError(who + "table step must be > 0");
  if (!std::isfinite(s_begin_m)) throw ProfileError(who + "table start must be finite");
  if (!until_rear_passed && !(s_end_m >= s_begin_m && std::isfinite(s_end_m))) {
    throw ProfileError(who + "table end must be finite and >= its start");
  }
  const double s_far = until_rear_passed ? path.s_max_m() + 4 * a : s_end_m;
  if ((s_far - s_begin_m) / h > static_cast<double>(kMaxRows)) {
    throw ProfileError(who + "table step too small for its length");
  }

  ConfigurationTable table;
  table.step_m_ = h;
  table.radius_m_ = r;
  RearTracker tracker(path, a, h);
  // Start on the first plate (s <= 0), where the rear is exactly a behind the front;
  // when the table begins later, follow the root there without keeping rows.
  double s_b = std::min(s_begin_m, 0.0) - a;
  for (double s_f = 0.0; s_f < s_begin_m; s_f += h) s_b = tracker.Next(s_f, s_b);
  double pitch = 0.0;
  for (size_t k = 0;; ++k) {
    const double s_f = s_begin_m + static_cast<double>(k) * h;
    s_b = tracker.Next(s_f, s_b);
    Vec p_b, t_b;
    tracker.RearAt(s_b, &p_b, &t_b);
    Configuration c =
        Evaluate(s_f, s_b, tracker.front_point(), tracker.front_tangent(), p_b, t_b, a, r);
    pitch = k == 0 ? c.pitch_rad : Unwrap(c.pitch_rad, pitch);
    c.pitch_rad = pitch;
    c.motor_front_rad = s_f / r + pitch;
    c.motor_rear_rad = s_b / r + pitch;
    if (k > 0 && s_b < table.rows_.back().s_rear_m) table.rear_monotonic_ = false;
    table.rows_.push_back(c);
    if (until_rear_passed ? s_b >= path.s_last_feature_m() : s_f >= s_end_m - 1e-12 * h) break;
    if (s_f > s_far)
      throw ProfileError(who + "the rear wheel never passes the last corner feature");
  }
  return table;
}

Configuration ConfigurationTable::At(double s_front_m) const {
  if (rows_.empty()) return Configuration{};
  const double x = (s_front_m - rows_.front().s_front_m) / step_m_;
  const size_t n = rows_.size();
  if (x >= 0.0 && x < static_cast<double>(n - 1)) {
    const size_t i = static_cast<size_t>(x);
    const double w = x - static_cast<double>(i);
    const Configuration &c0 = rows_[i], &c1 = rows_[i + 1];
    auto mix = [w](double u, double v) { return u + w * (v - u); };
    Configuration c;
    c.s_front_m = s_front_m;
    c.s_rear_m = mix(c0.s_rear_m, c1.s_rear_m);
    c.pitch_rad = mix(c0.pitch_rad, c1.pitch_rad);
    c.q_centre = mix(c0.q_centre, c1.q_centre);
    c.q_motor = mix(c0.q_motor, c1.q_motor);
    c.dpitch_ds_front = mix(c0.dpitch_ds_front, c1.dpitch_ds_front);
    c.motor_front_rad = mix(c0.motor_front_rad, c1.motor_front_rad);
    c.motor_rear_rad = mix(c0.motor_rear_rad, c1.motor_rear_rad);
    return c;
  }
  // Outside the table: both wheels on the plate of the nearest end, moving together.
  Configuration c = x < 0.0 ? rows_.front() : rows_.back();
  if (x >= 0.0 && s_front_m == c.s_front_m) return c;
  const double shift = s_front_m - c.s_front_m;
  c.s_front_m = s_front_m;
  c.s_rear_m += shift;
  c.q_centre = 1.0;
  c.q_motor = 1.0;
  c.dpitch_ds_front = 0.0;
  c.motor_front_rad += shift / radius_m_;
  c.motor_rear_rad += shift / radius_m_;
  return c;
}

double ConfigurationTable::FrontForRear(double s_rear_m) const {
  if (rows_.empty()) return s_rear_m;
  const Configuration &first = rows_.front(), &last = rows_.back();
  if (s_rear_m <= first.s_rear_m) return s_rear_m + (first.s_front_m - first.s_rear_m);
  if (s_rear_m >= last.s_rear_m && rear_monotonic_) {
    return s_rear_m + (last.s_front_m - last.s_rear_m);
  }
  size_t i = 0;  // first row whose rear reaches s_rear
  if (rear_monotonic_) {
    auto it = std::lower_bound(rows_.begin(), rows_.end(), s_rear_m,
                               [](const Configuration& c, double s) { return c.s_rear_m < s; });
    i = static_cast<size_t>(it - rows_.begin());
  } else {
    while (i < rows_.size() && rows_[i].s_rear_m < s_rear_m) ++i;
    if (i == rows_.size()) return s_rear_m + (last.s_front_m - last.s_rear_m);
  }
  const Configuration &c0 = rows_[i - 1], &c1 = rows_[i];
  const double w = (s_rear_m - c0.s_rear_m) / (c1.s_rear_m - c0.s_rear_m);
  return c0.s_front_m + w * (c1.s_front_m - c0.s_front_m);
}

}  // namespace occ::kin
