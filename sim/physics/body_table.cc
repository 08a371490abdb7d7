#include "sim/physics/body_table.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace occ::sim {
namespace {

using Vec = Eigen::Vector2d;
constexpr double kPi = 3.14159265358979323846;

std::string Where(const kin::OffsetPath& path, double sigma_m) {
  std::ostringstream s;
  s << path.name() << ": at sigma = " << sigma_m * 1e3 << " mm";
  return s.str();
}

// Chord between the two centres at separation d around sigma, minus a.
double ChordError(const kin::OffsetPath& path, double sigma_m, double d_m, double a_m) {
  return (path.Point(sigma_m + 0.5 * d_m) - path.Point(sigma_m - 0.5 * d_m)).norm() - a_m;
}

// Root of the chord error in [lo, hi] (g(lo) < 0 <= g(hi)) by the Illinois variant of
// regula falsi, to 1e-13 m.
double RefineSeparation(const kin::OffsetPath& path, double sigma_m, double a_m, double lo,
                        double hi) {
  double g_lo = ChordError(path, sigma_m, lo, a_m), g_hi = ChordError(path, sigma_m, hi, a_m);
  int side = 0;
  for (int k = 0; k < 100 && hi - lo > 1e-13; ++k) {
    const double x = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
    const double g = ChordError(path, sigma_m, x, a_m);
    if (g < 0.0) {
      lo = x;
      g_lo = g;
      if (side == -1) g_hi *= 0.5;
      side = -1;
    } else {
      hi = x;
      g_hi = g;
      if (side == 1) g_lo *= 0.5;
      side = 1;
    }
    if (std::abs(g) < 1e-14) return x;
  }
  return 0.5 * (lo + hi);
}

// Smallest arc separation whose chord is a (a chord is never longer than its arc, so
// the root is >= a). `guess` (the previous row's separation, or a) brackets it when the
// step is small; otherwise a forward scan from a does.
double SolveSeparation(const kin::OffsetPath& path, double sigma_m, double a_m, double guess,
                       double max_change) {
  if (ChordError(path, sigma_m, a_m, a_m) >= -1e-13) return a_m;
  const double lo = std::max(a_m, guess - max_change), hi = guess + max_change;
  if (ChordError(path, sigma_m, lo, a_m) < 0.0 && ChordError(path, sigma_m, hi, a_m) >= 0.0) {
    return RefineSeparation(path, sigma_m, a_m, lo, hi);
  }
  double scan_lo = a_m, scan_hi = a_m;
  const double scan = 0.01 * a_m;
  while (ChordError(path, sigma_m, scan_hi, a_m) < 0.0) {
    scan_lo = scan_hi;
    scan_hi += scan;
    if (scan_hi > 4.0 * a_m) {
      throw kin::ProfileError(Where(path, sigma_m) + ": no rigid configuration (chord < a)");
    }
  }
  return RefineSeparation(path, sigma_m, a_m, scan_lo, scan_hi);
}

BodyPose Lerp(const BodyPose& a, const BodyPose& b, double w) {
  auto l = [w](double x, double y) { return x + w * (y - x); };
  auto lv = [w](const Vec& x, const Vec& y) -> Vec { return x + w * (y - x); };
  BodyPose p;
  p.sigma_m = l(a.sigma_m, b.sigma_m);
  p.s_front_m = l(a.s_front_m, b.s_front_m);
  p.s_rear_m = l(a.s_rear_m, b.s_rear_m);
  p.pitch_rad = l(a.pitch_rad, b.pitch_rad);
  p.ds_front = l(a.ds_front, b.ds_front);
  p.ds_rear = l(a.ds_rear, b.ds_rear);
  p.dpitch = l(a.dpitch, b.dpitch);
  p.ddpitch = l(a.ddpitch, b.ddpitch);
  p.com = lv(a.com, b.com);
  p.dcom = lv(a.dcom, b.dcom);
  p.ddcom = lv(a.ddcom, b.ddcom);
  p.mass_kg = l(a.mass_kg, b.mass_kg);
  p.dmass_kg_m = l(a.dmass_kg_m, b.dmass_kg_m);
  p.inv_mass_1_kg = l(a.inv_mass_1_kg, b.inv_mass_1_kg);
  p.p_front = lv(a.p_front, b.p_front);
  p.p_rear = lv(a.p_rear, b.p_rear);
  p.n_front = lv(a.n_front, b.n_front).normalized();
  p.n_rear = lv(a.n_rear, b.n_rear).normalized();
  p.t_front = lv(a.t_front, b.t_front).normalized();
  p.t_rear = lv(a.t_rear, b.t_rear).normalized();
  return p;
}

// Straight-plate extrapolation beyond an end row by `ds` of sigma.
BodyPose Extrapolate(const BodyPose& end, double ds) {
  BodyPose p = end;
  p.sigma_m += ds;
  p.s_front_m += ds * end.ds_front;
  p.s_rear_m += ds * end.ds_rear;
  p.pitch_rad += ds * end.dpitch;
  p.com += ds * end.dcom;
  p.p_front += ds * end.ds_front * end.t_front;
  p.p_rear += ds * end.ds_rear * end.t_rear;
  return p;
}

}  // namespace

BodyTable::BodyTable(const kin::OffsetPath& path, const BodyParamsForTable& params,
                     double s_front_begin_m, double s_rear_end_m, double step_m)
    : step_m_(step_m), inv_step_(1.0 / step_m) {
  const double a = params.wheel_distance_m;
  const double sigma0 = s_front_begin_m - 0.5 * a;  // robot starts on the straight first plate
  const double sigma1 = s_rear_end_m + 0.5 * a;     // and ends on the straight last plate
  if (!(sigma1 > sigma0 + 2 * step_m)) {
    throw kin::ProfileError(path.name() + ": body table needs s_rear_end > s_front_begin - a");
  }
  const size_t n = static_cast<size_t>(std::ceil((sigma1 - sigma0) / step_m)) + 1;
  rows_.resize(n);
  const double w_front = params.l_rear_m / (params.l_front_m + params.l_rear_m);
  double last_pitch = 0.0, d = a;
  for (size_t j = 0; j < n; ++j) {
    BodyPose& r = rows_[j];
    r.sigma_m = sigma0 + step_m * double(j);
    // |d(separation)/dsigma| <= 2 while neither centre backs up.
    d = SolveSeparation(path, r.sigma_m, a, d, 2.5 * step_m);
    r.s_front_m = r.sigma_m + 0.5 * d;
    r.s_rear_m = r.sigma_m - 0.5 * d;
    r.p_front = path.Point(r.s_front_m);
    r.p_rear = path.Point(r.s_rear_m);
    r.t_front = path.Tangent(r.s_front_m);
    r.t_rear = path.Tangent(r.s_rear_m);
    r.n_front = path.Normal(r.s_front_m);
    r.n_rear = path.Normal(r.s_rear_m);
    const Vec chord = r.p_front - r.p_rear;
    double pitch = std::atan2(chord.y(), chord.x());
    if (j > 0) pitch += 2 * kPi * std::round((last_pitch - pitch) / (2 * kPi));
    r.pitch_rad = last_pitch = pitch;
    const Vec body_normal(-std::sin(pitch), std::cos(pitch));
    r.com = r.p_rear + w_front * chord + params.com_height_m * body_normal;
    if (j > 0 && (r.s_front_m < rows_[j - 1].s_front_m - 1e-12 ||
                  r.s_rear_m < rows_[j - 1].s_rear_m - 1e-12)) {
      throw kin::ProfileError(Where(path, r.sigma_m) +
                              ": the configuration folds (a wheel centre would back up); a "
                              "rigid robot cannot cross this profile forward");
    }
  }
  for (size_t j = 0; j < n; ++j) {
    const size_t lo = j == 0 ? 0 : j - 1, hi = j + 1 == n ? n - 1 : j + 1;
    const double h = step_m * double(hi - lo);
    rows_[j].ds_front = (rows_[hi].s_front_m - rows_[lo].s_front_m) / h;
    rows_[j].ds_rear = (rows_[hi].s_rear_m - rows_[lo].s_rear_m) / h;
    rows_[j].dpitch = (rows_[hi].pitch_rad - rows_[lo].pitch_rad) / h;
    rows_[j].dcom = (rows_[hi].com - rows_[lo].com) / h;
  }
  for (size_t j = 0; j < n; ++j) {
    BodyPose& r = rows_[j];
    r.mass_kg =
        params.mass_kg * r.dcom.squaredNorm() + params.pitch_inertia_kg_m2 * r.dpitch * r.dpitch;
  }
  for (size_t j = 0; j < n; ++j) {
    const size_t lo = j == 0 ? 0 : j - 1, hi = j + 1 == n ? n - 1 : j + 1;
    const double h = step_m * double(hi - lo);
    rows_[j].ddpitch = (rows_[hi].dpitch - rows_[lo].dpitch) / h;
    rows_[j].ddcom = (rows_[hi].dcom - rows_[lo].dcom) / h;
    rows_[j].dmass_kg_m = (rows_[hi].mass_kg - rows_[lo].mass_kg) / h;
    rows_[j].inv_mass_1_kg = 1.0 / rows_[j].mass_kg;
  }
}

BodyPose BodyTable::At(double sigma_m) const {
  const double x = (sigma_m - rows_.front().sigma_m) / step_m_;
  if (x <= 0.0) return Extrapolate(rows_.front(), sigma_m - rows_.front().sigma_m);
  const size_t last = rows_.size() - 1;
  if (x >= double(last)) return Extrapolate(rows_.back(), sigma_m - rows_.back().sigma_m);
  const size_t j = static_cast<size_t>(x);
  return Lerp(rows_[j], rows_[j + 1], x - double(j));
}

double BodyTable::SigmaForFront(double s_front_m) const {
  if (s_front_m <= rows_.front().s_front_m) {
    return rows_.front().sigma_m + (s_front_m - rows_.front().s_front_m) / rows_.front().ds_front;
  }
  if (s_front_m >= rows_.back().s_front_m) {
    return rows_.back().sigma_m + (s_front_m - rows_.back().s_front_m) / rows_.back().ds_front;
  }
  const auto it = std::lower_bound(rows_.begin(), rows_.end(), s_front_m,
                                   [](const BodyPose& r, double s) { return r.s_front_m < s; });
  const BodyPose& b = *it;
  const BodyPose& a = *(it - 1);
  const double span = b.s_front_m - a.s_front_m;
  const double w = span > 0 ? (s_front_m - a.s_front_m) / span : 0.0;
  return a.sigma_m + w * (b.sigma_m - a.sigma_m);
}

}  // namespace occ::sim
