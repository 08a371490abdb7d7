#include "kinematics/closed_forms.h"

#include <cmath>

namespace occ::kin::thesis {
namespace {
constexpr double kPi = 3.14159265358979323846;
double Sq(double x) { return x * x; }
}  // namespace

// Eq. B.2 (= eq. 3.1 divided by v_f).
double ConcaveRatio(double gamma_rad, double a_m, double x_m) {
  const double sg = std::sin(gamma_rad);
  return -std::cos(gamma_rad) + x_m * Sq(sg) / std::sqrt(Sq(a_m) - Sq(x_m * sg));
}

// Eq. 3.2 divided by v_f.
double ConcaveNinetyRatio(double a_m, double x_m) { return x_m / std::sqrt(Sq(a_m) - Sq(x_m)); }

// Section B.2: s = cos(π - γ/2)·l with l = 2r·sin((γ - π)/2), i.e. s = 2r·cos²(γ/2).
double ConvexOffset(double gamma_rad, double r_m) {
  return 2.0 * r_m * Sq(std::cos(gamma_rad / 2.0));
}

// Eq. B.4.
double ConvexSymmetryTravel(double gamma_rad, double a_m, double r_m) {
  const double y = a_m * std::sqrt(2.0 * (std::cos(gamma_rad) + 1.0)) / 2.0;
  return (-y + ConvexOffset(gamma_rad, r_m)) / std::sin(gamma_rad);
}

// Eq. B.5 (= eq. 3.7 divided by v_f); eq. B.8 / 3.8 with the rear's remaining travel.
double ConvexArcRatio(double a_m, double r_m, double x_m) {
  const double alpha = x_m / r_m;
  const double y = 2.0 * r_m * Sq(std::sin(x_m / (2.0 * r_m)));
  return std::cos(alpha) + std::sin(alpha) * y / std::sqrt(Sq(a_m) - Sq(y));
}

// Eq. B.3 (= eq. 3.3 divided by v_f); eq. B.7 / 3.5 with the rear's remaining travel.
double ConvexPlateRatio(double gamma_rad, double a_m, double r_m, double x_m) {
  const double sg = std::sin(gamma_rad);
  const double y = -x_m * sg + ConvexOffset(gamma_rad, r_m);
  return -std::cos(gamma_rad) - sg * y / std::sqrt(Sq(a_m) - Sq(y));
}

// Eq. 3.4 (and 3.6 with the rear's remaining travel), divided by the leader's speed.
double ConvexTwoSeventyPlateRatio(double a_m, double r_m, double x_m) {
  return (x_m + r_m) / std::sqrt(Sq(a_m) - Sq(x_m + r_m));
}

// Eq. B.6 times v_x.
ConvexPhases ConvexPhaseTravel(double gamma_rad, double a_m, double r_m) {
  const double x1 = r_m * (gamma_rad - kPi);
  const double a_sym = ConvexSymmetryTravel(gamma_rad, a_m, r_m);
  const double x2 = x1 + a_sym;
  return {x1, x2, x1 + 2.0 * a_sym, 2.0 * x2};
}

// Eq. B.13, as in the thesis' class i_drive (appendix C.1): the rear centre p_b is the
// intersection of the circle of radius a around the front centre (origin) with the
// circle of radius r around the first corner C_b at (-Δx, -Δy); the ICR is where the
// normals of both wheel paths (lines through the centres and their corners) meet.
double IProfileArcsRatio(double a_m, double r_m, double thickness_m, double alpha_rad) {
  const double a = a_m, r = r_m, i = thickness_m;
  const double chord = 2.0 * r * std::sin(alpha_rad / 2.0);
  const double dx = i + chord * std::cos(alpha_rad / 2.0);
  const double dy = r - chord * std::sin(alpha_rad / 2.0);
  const double d2 = Sq(dx) + Sq(dy);
  const double root = std::sqrt(-Sq(Sq(r)) + 2.0 * (Sq(a) + d2) * Sq(r) - Sq(Sq(a)) +
                                2.0 * Sq(a) * d2 - Sq(Sq(dx)) - 2.0 * Sq(dx) * Sq(dy) - Sq(Sq(dy)));
  const double k = Sq(r) - Sq(a) - d2;
  const double x_pb = -(dy * root - dx * k) / (2.0 * d2);
  const double y_pb = (dx * root + dy * k) / (2.0 * d2);
  const double m_f = 1.0 / std::tan(alpha_rad);
  const double m_b = (-dy - y_pb) / (-dx - x_pb);
  const double q_b = -dy + m_b * dx;
  const double x_icr = q_b / (m_f - m_b);
  const double y_icr = m_f * x_icr;
  const double f = std::hypot(x_icr, y_icr);
  const double b = std::hypot(x_pb - x_icr, y_pb - y_icr);
  return b / f;
}

// Eq. B.15 times v_x: Δx_sym = (a + I)/2 = I + r·sin(α_sym).
double IProfileSymmetryTravel(double a_m, double r_m, double thickness_m) {
  return std::abs(std::asin((thickness_m - (a_m + thickness_m) / 2.0) / r_m) * r_m);
}

// Eq. B.14 times v_x.
IProfilePhases IProfilePhaseTravel(double a_m, double r_m, double thickness_m) {
  const double x1 = r_m * kPi / 2.0;
  const double x2 = x1 + thickness_m;
  const double sym = IProfileSymmetryTravel(a_m, r_m, thickness_m);
  const double x3 = x2 + sym;
  const double x4 = x2 + 2.0 * sym;
  return {x1, x2, x3, x4, x4 + thickness_m, 2.0 * x3};
}

ScheduleStep Schedule(Edge edge, double gamma_rad, double thickness_m, double a_m, double r_m,
                      double x_m) {
  ScheduleStep out;
  auto front = [&](int phase, double ratio) {
    out.front_leads = true;
    out.follower_ratio = ratio;
    out.phase = phase;
    return out;
  };
  auto rear = [&](int phase, double ratio) {
    out.front_leads = false;
    out.follower_ratio = ratio;
    out.phase = phase;
    return out;
  };
  if (edge == Edge::kConcave) {  // class fefoconc: until t = a / v
    if (x_m < a_m) return front(1, ConcaveRatio(gamma_rad, a_m, x_m));
  } else if (edge == Edge::kConvex) {  // class fefoconv
    const ConvexPhases p = ConvexPhaseTravel(gamma_rad, a_m, r_m);
    if (x_m < p.x1) return front(1, ConvexArcRatio(a_m, r_m, x_m));
    if (x_m < p.x2) return front(2, ConvexPlateRatio(gamma_rad, a_m, r_m, x_m - p.x1));
    if (x_m < p.x3) return rear(3, ConvexPlateRatio(gamma_rad, a_m, r_m, p.x3 - x_m));
    if (x_m < p.x4) return rear(4, ConvexArcRatio(a_m, r_m, p.x4 - x_m));
  } else {  // class i_drive, gamma = 3π/2 on both corners
    const double g = 1.5 * kPi;
    const IProfilePhases p = IProfilePhaseTravel(a_m, r_m, thickness_m);
    if (x_m < p.x1) return front(1, ConvexArcRatio(a_m, r_m, x_m));              // B.9
    if (x_m < p.x2) return front(2, ConvexPlateRatio(g, a_m, r_m, x_m - p.x1));  // B.11
    if (x_m < p.x3) {
      return front(3, IProfileArcsRatio(a_m, r_m, thickness_m, (x_m - p.x2) / r_m));  // B.13
    }
    if (x_m < p.x4) return rear(4, IProfileArcsRatio(a_m, r_m, thickness_m, (p.x4 - x_m) / r_m));
    if (x_m < p.x5) return rear(5, ConvexPlateRatio(g, a_m, r_m, p.x5 - x_m));  // B.12
    if (x_m < p.x6) return rear(6, ConvexArcRatio(a_m, r_m, p.x6 - x_m));       // B.10
  }
  out.done = true;
  out.phase = 0;
  out.follower_ratio = 1.0;
  return out;
}

}  // namespace occ::kin::thesis
