// The thesis' closed forms (eqs 3.1-3.8, B.2-B.15) against the numeric configuration
// table: equal inside their true domains, and pinned where they break (docs/DESIGN.md §2).
#include "kinematics/closed_forms.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "kinematics/configuration.h"

namespace occ::kin {
namespace {

constexpr double kR = 0.030;
constexpr double kA = 0.050;
constexpr double kPi = 3.14159265358979323846;
constexpr double kTol = 1e-9;

ConfigurationTable Table(const std::string& spec) {
  return ConfigurationTable::Build(OffsetPath(ProfileFromSpec(spec), kR), kA, 1e-4);
}

// Compares `formula(row)` with `numeric(row)` on every row where `in_domain(row)`;
// returns how many rows were compared.
int Compare(const ConfigurationTable& t, const std::function<bool(const Configuration&)>& in_domain,
            const std::function<double(const Configuration&)>& formula,
            const std::function<double(const Configuration&)>& numeric, const std::string& what) {
  int n = 0;
  for (const auto& c : t.rows()) {
    if (!in_domain(c)) continue;
    const double f = formula(c), q = numeric(c);
    EXPECT_NEAR(f, q, kTol * std::max(1.0, std::abs(q))) << what << " at s_front " << c.s_front_m;
    ++n;
  }
  return n;
}

double QCentre(const Configuration& c) { return c.q_centre; }
double InverseQCentre(const Configuration& c) { return 1.0 / c.q_centre; }

TEST(ClosedForms, ConcaveEquationB2EqualsNumericCentreRatioWhileTheRearIsOnTheFloor) {
  for (double deg : {90.0, 100.0, 120.0, 135.0, 150.0, 170.0}) {
    const double g = deg * kPi / 180.0;
    const auto t = Table("concave:" + std::to_string(deg));
    const int n = Compare(
        t, [](const Configuration& c) { return c.s_front_m > 0 && c.s_front_m < kA - 1e-3; },
        [&](const Configuration& c) { return thesis::ConcaveRatio(g, kA, c.s_front_m); }, QCentre,
        "B.2 " + std::to_string(deg));
    EXPECT_GT(n, 400);
  }
  const auto t90 = Table("concave:90");
  Compare(
      t90, [](const Configuration& c) { return c.s_front_m > 0 && c.s_front_m < kA - 1e-3; },
      [](const Configuration& c) { return thesis::ConcaveNinetyRatio(kA, c.s_front_m); }, QCentre,
      "3.2");
}

TEST(ClosedForms, ConcaveFormulaIsWrongOnceTheRearWheelPassesTheKink) {
  // For γ > 90° eq. 3.1 stays finite past x = a, but both wheels are on the wall: q_c = 1.
  const double g = 120.0 * kPi / 180.0;
  const auto t = Table("concave:120");
  const double x = kA + 0.002;
  EXPECT_NEAR(t.At(x).q_centre, 1.0, 1e-12);
  EXPECT_GT(std::abs(thesis::ConcaveRatio(g, kA, x) - 1.0), 0.5);
  // At the kink the true ratio jumps from 1/|cos γ| to 1.
  EXPECT_NEAR(thesis::ConcaveRatio(g, kA, kA - 1e-12), 1.0 / std::abs(std::cos(g)), 1e-5);
}

TEST(ClosedForms, ConcaveNinetyCentreRatioGrowsWithoutBound) {
  // Eq. 3.2 -> infinity as x -> a: the thesis' "theoretical speeds become infinite".
  EXPECT_GT(thesis::ConcaveNinetyRatio(kA, kA - 1e-9), 1e3);
  EXPECT_TRUE(std::isnan(thesis::ConcaveNinetyRatio(kA, kA + 1e-6)));
}

TEST(ClosedForms, ConvexPhasesMatchNumericCentreRatio) {
  for (double deg : {200.0, 225.0, 250.0, 270.0}) {
    const double g = deg * kPi / 180.0;
    const auto t = Table("convex:" + std::to_string(deg));
    const double x1 = kR * (g - kPi);  // arc length: point 1 -> point 2
    const std::string tag = " at " + std::to_string(deg);
    // Phase 1 (B.5): front on the arc, rear on plate 1.
    int n = Compare(
        t,
        [&](const Configuration& c) {
          return c.s_front_m > 1e-6 && c.s_front_m < x1 && c.s_rear_m < 0;
        },
        [&](const Configuration& c) { return thesis::ConvexArcRatio(kA, kR, c.s_front_m); },
        QCentre, "B.5" + tag);
    EXPECT_GT(n, 50);
    // Phase 2 (B.3): front on plate 2, rear on plate 1.
    auto plates = [&](const Configuration& c) { return c.s_front_m > x1 && c.s_rear_m < 0; };
    n = Compare(
        t, plates,
        [&](const Configuration& c) {
          return thesis::ConvexPlateRatio(g, kA, kR, c.s_front_m - x1);
        },
        QCentre, "B.3" + tag);
    EXPECT_GT(n, 20);
    // Phase 3 (B.7): the same situation seen from the rear, its travel left to point 1.
    Compare(
        t, plates,
        [&](const Configuration& c) { return thesis::ConvexPlateRatio(g, kA, kR, -c.s_rear_m); },
        InverseQCentre, "B.7" + tag);
    // Phase 4 (B.8): rear on the arc, front on plate 2.
    n = Compare(
        t, [&](const Configuration& c) { return c.s_rear_m > 0 && c.s_rear_m < x1 - 1e-6; },
        [&](const Configuration& c) { return thesis::ConvexArcRatio(kA, kR, x1 - c.s_rear_m); },
        InverseQCentre, "B.8" + tag);
    EXPECT_GT(n, 50);
  }
}

TEST(ClosedForms, ConvexTwoSeventySpecialCaseEquations34And36) {
  const auto t = Table("convex:270");
  const double x1 = kR * kPi / 2;
  const int n = Compare(
      t, [&](const Configuration& c) { return c.s_front_m > x1 && c.s_rear_m < 0; },
      [&](const Configuration& c) {
        return thesis::ConvexTwoSeventyPlateRatio(kA, kR, c.s_front_m - x1);
      },
      QCentre, "3.4");
  EXPECT_GT(n, 20);
  Compare(
      t, [&](const Configuration& c) { return c.s_front_m > x1 && c.s_rear_m < 0; },
      [&](const Configuration& c) {
        return thesis::ConvexTwoSeventyPlateRatio(kA, kR, -c.s_rear_m);
      },
      InverseQCentre, "3.6");
}

TEST(ClosedForms, ConvexSymmetryPointOfB4IsWhereBothCentresMoveAlike) {
  for (double deg : {200.0, 225.0, 270.0}) {
    const double g = deg * kPi / 180.0;
    const OffsetPath path(ProfileFromSpec("convex:" + std::to_string(deg)), kR);
    const auto p = thesis::ConvexPhaseTravel(g, kA, kR);
    const auto at = ConfigurationTable::Build(path, kA, 1e-4, p.x2, p.x2);  // B.6 halftime
    EXPECT_NEAR(at.rows()[0].q_centre, 1.0, kTol) << deg;
    // Symmetry: the rear is as far before point 1 as the front is past point 2.
    EXPECT_NEAR(-at.rows()[0].s_rear_m, p.x2 - p.x1, kTol) << deg;
  }
}

TEST(ClosedForms, IProfileSixPhasesMatchNumericCentreRatioAtTenMillimetres) {
  const double thick = 0.010, g = 1.5 * kPi, arc = kR * kPi / 2;
  const auto t = Table("iprofile:10");
  const double x1 = arc, x2 = arc + thick;  // geometry: arc 1, plate end, arc 2
  int n = Compare(
      t, [&](const Configuration& c) { return c.s_front_m > 1e-6 && c.s_front_m < x1; },
      [&](const Configuration& c) { return thesis::ConvexArcRatio(kA, kR, c.s_front_m); }, QCentre,
      "B.9");
  EXPECT_GT(n, 100);
  n = Compare(
      t, [&](const Configuration& c) { return c.s_front_m > x1 && c.s_front_m < x2; },
      [&](const Configuration& c) { return thesis::ConvexPlateRatio(g, kA, kR, c.s_front_m - x1); },
      QCentre, "B.11");
  EXPECT_GT(n, 50);
  auto arcs = [&](const Configuration& c) {
    return c.s_front_m > x2 + 1e-6 && c.s_front_m < x2 + arc - 1e-6 && c.s_rear_m > 0 &&
           c.s_rear_m < arc;
  };
  n = Compare(
      t, arcs,
      [&](const Configuration& c) {
        return thesis::IProfileArcsRatio(kA, kR, thick, (c.s_front_m - x2) / kR);
      },
      QCentre, "B.13");
  EXPECT_GT(n, 300);
  Compare(
      t, arcs,
      [&](const Configuration& c) {
        return thesis::IProfileArcsRatio(kA, kR, thick, (arc - c.s_rear_m) / kR);
      },
      InverseQCentre, "B.13 situation 4");
  n = Compare(
      t, [&](const Configuration& c) { return c.s_rear_m > x1 && c.s_rear_m < x2; },
      [&](const Configuration& c) { return thesis::ConvexPlateRatio(g, kA, kR, x2 - c.s_rear_m); },
      InverseQCentre, "B.12");
  EXPECT_GT(n, 50);
  n = Compare(
      t,
      [&](const Configuration& c) {
        return c.s_rear_m > x2 + 1e-6 && c.s_rear_m < x2 + arc - 1e-6;
      },
      [&](const Configuration& c) { return thesis::ConvexArcRatio(kA, kR, x2 + arc - c.s_rear_m); },
      InverseQCentre, "B.10");
  EXPECT_GT(n, 100);
}

TEST(ClosedForms, IProfilePhaseSchemeHoldsOnlyBecauseThicknessIsTenMillimetres) {
  // I = sqrt(a² - r²) - r = 10 mm: the rear enters arc 1 exactly as the front enters
  // arc 2, so "front on the plate's end" (B.11) and "both on arcs" (B.13) meet.
  EXPECT_NEAR(std::sqrt(kA * kA - kR * kR) - kR, 0.010, 1e-15);
  const double arc = kR * kPi / 2, g = 1.5 * kPi;
  for (double thick : {0.010, 0.020}) {
    const OffsetPath path(ProfileFromSpec("iprofile:" + std::to_string(thick * 1e3)), kR);
    const double x2 = arc + thick;
    const auto at = ConfigurationTable::Build(path, kA, 1e-4, x2, x2);
    const auto late2 = ConfigurationTable::Build(path, kA, 1e-4, x2 - 1e-3, x2 - 1e-3);
    const double b11 = thesis::ConvexPlateRatio(g, kA, kR, thick - 1e-3);
    if (thick == 0.010) {
      EXPECT_NEAR(at.rows()[0].s_rear_m, 0.0, 1e-12);
      EXPECT_NEAR(b11, late2.rows()[0].q_centre, kTol);
    } else {
      // Thicker: the rear is already on arc 1 while the front is still on the plate's
      // end, and the thesis' phase-2 formula, which assumes it on the top plate, is wrong.
      EXPECT_GT(at.rows()[0].s_rear_m, 0.005);
      EXPECT_GT(late2.rows()[0].s_rear_m, 0.0);
      EXPECT_GT(std::abs(b11 - late2.rows()[0].q_centre), 0.01);
    }
  }
}

TEST(ClosedForms, IProfileBothCentresMoveAlikeAwayFromTheHalftimeToo) {
  // f = b (q_c = 1) at the B.14 halftime x3, and also twice more: on the way onto the
  // plate's end and off it. Only the middle one is a symmetry point.
  const auto t = Table("iprofile:10");
  const auto p = thesis::IProfilePhaseTravel(kA, kR, 0.010);
  std::vector<double> crossings;
  const auto& rows = t.rows();
  for (size_t i = 1; i < rows.size(); ++i) {
    const double d0 = rows[i - 1].q_centre - 1, d1 = rows[i].q_centre - 1;
    if (d0 * d1 < 0) crossings.push_back(rows[i].s_front_m);
  }
  ASSERT_EQ(crossings.size(), 3u);
  EXPECT_NEAR(crossings[1], p.x3, 2e-4);
  EXPECT_GT(std::abs(crossings[0] - p.x3), 0.02);
  EXPECT_GT(std::abs(crossings[2] - p.x3), 0.02);
}

TEST(ClosedForms, ScheduleFollowsTheThesisClasses) {
  const double g = 1.5 * kPi;
  const auto p = thesis::ConvexPhaseTravel(g, kA, kR);
  EXPECT_NEAR(p.x1, kR * kPi / 2, 1e-15);
  EXPECT_NEAR(p.x4, 2 * p.x2, 1e-15);
  auto s = thesis::Schedule(thesis::Edge::kConvex, g, 0, kA, kR, 0.5 * (p.x2 + p.x3));
  EXPECT_FALSE(s.front_leads);
  EXPECT_EQ(s.phase, 3);
  s = thesis::Schedule(thesis::Edge::kConcave, kPi / 2, 0, kA, kR, kA + 1e-3);
  EXPECT_TRUE(s.done);
  const auto ip = thesis::IProfilePhaseTravel(kA, kR, 0.010);
  EXPECT_NEAR(ip.x3 - ip.x2, kR * std::asin(2.0 / 3.0), 1e-15);  // B.15: 21.89 mm
  s = thesis::Schedule(thesis::Edge::kIProfile, g, 0.010, kA, kR, ip.x5 + 1e-4);
  EXPECT_EQ(s.phase, 6);
  EXPECT_FALSE(s.front_leads);
}

}  // namespace
}  // namespace occ::kin
