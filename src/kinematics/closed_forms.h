// The thesis' closed forms for the wheel-centre speed ratio (chapter 3, appendix B),
// kept as reference functions. They give q_c = v_b / v_f (or its inverse where the
// rear leads), NOT the motor ratio q_m that body-mounted encoders need (docs/DESIGN.md §2).
//
// The argument x is the leading wheel's travel, which the thesis writes v·t (or
// n·2πr when discretised by revolutions); all lengths in metres, angles in radians.
// Each function is exact only inside the domain stated beside it; where the thesis
// uses them outside it, test/kinematics/closed_forms_test.cc pins the error.
#pragma once

#include <string>

namespace occ::kin::thesis {

// Eq. 3.1 / B.2, concave edge of interior angle gamma in [π/2, π): front travel x past
// the kink, rear still on the first plate. Domain: 0 <= x < a (the rear reaches the
// kink at x = a; after that q_c = 1, but the formula goes on).
double ConcaveRatio(double gamma_rad, double a_m, double x_m);
// Eq. 3.2: gamma = π/2 special case of eq. 3.1; -> infinity as x -> a.
double ConcaveNinetyRatio(double a_m, double x_m);

// Section B.2 auxiliary s = 2r·cos²(γ/2) (distance of the plate-1 offset line to
// point 2 along the plate-2 normal).
double ConvexOffset(double gamma_rad, double r_m);
// Eq. B.4: front travel past point 2 (arc end) to the symmetry point where f = b.
double ConvexSymmetryTravel(double gamma_rad, double a_m, double r_m);
// Eq. 3.7 / B.5 (phase 1): front on the arc, x = its travel from point 1 (arc start),
// rear on plate 1. Domain: 0 <= x <= r(γ - π). Returns v_b / v_f.
// Eq. 3.8 / B.8 (phase 4) is the same function of the rear's remaining arc travel,
// returning v_f / v_b.
double ConvexArcRatio(double a_m, double r_m, double x_m);
// Eq. 3.3 / B.3 (phase 2): front on plate 2, x = its travel past point 2, rear on
// plate 1. Returns v_b / v_f. Eq. 3.5 / B.7 (phase 3) is the same function of the
// rear's remaining travel to point 1, returning v_f / v_b. Eqs. 3.4 / 3.6: γ = 3π/2.
double ConvexPlateRatio(double gamma_rad, double a_m, double r_m, double x_m);
// Eqs. 3.4 / 3.6: ConvexPlateRatio at γ = 3π/2, (x + r) / sqrt(a² - (x + r)²).
double ConvexTwoSeventyPlateRatio(double a_m, double r_m, double x_m);

// Eq. B.6 phase boundaries as leading travel x_i = v_x·t_i.
struct ConvexPhases {
  double x1, x2, x3, x4;
};
ConvexPhases ConvexPhaseTravel(double gamma_rad, double a_m, double r_m);

// Eq. B.13 (I-profile situation 3): front on the second arc at angle alpha from its
// start (point 2f), rear on the first arc; I is the plate thickness. Returns b / f =
// v_b / v_f. Situation 4 uses the rear's remaining angle and returns v_f / v_b.
// Transcribed from the thesis' appendix C.1 code, in its moving frame at the front.
double IProfileArcsRatio(double a_m, double r_m, double thickness_m, double alpha_rad);
// Eq. B.15: travel r·|α_sym| of the leading wheel from point 2f to the symmetry point.
double IProfileSymmetryTravel(double a_m, double r_m, double thickness_m);
// Eq. B.14 phase boundaries as leading travel x_i = v_x·t_i.
struct IProfilePhases {
  double x1, x2, x3, x4, x5, x6;
};
IProfilePhases IProfilePhaseTravel(double a_m, double r_m, double thickness_m);

// The thesis' Appendix C.1 schedules (classes fefoconc, fefoconv, i_drive) as one
// function of the progress x: which pair leads, the follower's speed as a fraction
// of the leader's, and the phase. done = true once x passes the last phase.
enum class Edge { kConcave, kConvex, kIProfile };
struct ScheduleStep {
  bool front_leads = true;
  double follower_ratio = 1.0;  // follower speed / leader speed (may be > 1 or inf)
  int phase = 0;                // 1-based phase of the thesis; 0 when done
  bool done = false;
};
ScheduleStep Schedule(Edge edge, double gamma_rad, double thickness_m, double a_m, double r_m,
                      double x_m);

}  // namespace occ::kin::thesis
