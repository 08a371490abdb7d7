// Offset path and rigid-robot configuration table (docs/DESIGN.md §2), against geometry
// that follows from r = 30 mm, a = 50 mm alone.
#include "kinematics/configuration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace occ::kin {
namespace {

constexpr double kR = 0.030;
constexpr double kA = 0.050;
constexpr double kPi = 3.14159265358979323846;

ConfigurationTable Table(const std::string& spec, double step = 1e-4) {
  return ConfigurationTable::Build(OffsetPath(ProfileFromSpec(spec), kR), kA, step);
}

double SteelDistance(const Profile& p, const Eigen::Vector2d& x) {
  double d = 1e9;
  for (size_t j = 0; j + 1 < p.corners.size(); ++j) {
    const Eigen::Vector2d a = p.corners[j], ab = p.corners[j + 1] - a;
    const double t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    d = std::min(d, (x - a - t * ab).norm());
  }
  return d;
}

const char* kProfiles[] = {"flat",     "concave:90",  "concave:135", "convex:225", "convex:270",
                           "iprofile", "step:10",     "step:50",     "step:-10",   "lprofile",
                           "tprofile", "tprofile:20", "bulb",        "triangle"};

TEST(OffsetPath, WheelCentreStaysExactlyOneRadiusFromTheSteel) {
  for (const char* spec : kProfiles) {
    const Profile p = ProfileFromSpec(spec);
    const OffsetPath path(p, kR);
    for (double s = path.s_min_m(); s <= path.s_max_m(); s += 5e-4) {
      ASSERT_NEAR(SteelDistance(p, path.Point(s)), kR, 1e-12) << spec << " at s = " << s;
    }
  }
}

TEST(OffsetPath, PathIsContinuousWithUnitTangents) {
  for (const char* spec : kProfiles) {
    const OffsetPath path(ProfileFromSpec(spec), kR);
    const double h = 1e-6;
    for (double s = path.s_min_m() - 0.01; s <= path.s_max_m() + 0.01; s += 1e-3) {
      ASSERT_LE((path.Point(s + h) - path.Point(s)).norm(), h * (1 + 1e-9)) << spec << " " << s;
      ASSERT_NEAR(path.Tangent(s).norm(), 1.0, 1e-12);
      ASSERT_NEAR(path.Tangent(s).dot(path.Normal(s)), 0.0, 1e-12);
    }
  }
}

TEST(OffsetPath, ArcLengthStartsAtTheFirstFeatureAndExtrapolatesStraight) {
  const OffsetPath concave(ProfileFromSpec("concave:90"), kR);
  EXPECT_NEAR((concave.Point(0.0) - Eigen::Vector2d(-kR, kR)).norm(), 0.0, 1e-15);  // the kink
  const OffsetPath convex(ProfileFromSpec("convex:270"), kR);
  EXPECT_NEAR((convex.Point(0.0) - Eigen::Vector2d(0, kR)).norm(), 0.0, 1e-15);  // arc start
  EXPECT_NEAR(convex.s_last_feature_m(), kR * kPi / 2, 1e-15);
  // Beyond both ends: straight along the first and last plate.
  EXPECT_NEAR((convex.Point(convex.s_min_m() - 1.0) - Eigen::Vector2d(-1.3, kR)).norm(), 0, 1e-12);
  EXPECT_NEAR(convex.Tangent(convex.s_max_m() + 1.0).y(), -1.0, 1e-15);
  EXPECT_NEAR(convex.Normal(convex.s_max_m() + 1.0).x(), 1.0, 1e-15);
}

TEST(OffsetPath, StepLowerThanRadiusTrimsTheWallAndJoinsPlateToArc) {
  // A 10 mm step: the wheel touches the step's corner while still on the floor, at
  // x = -sqrt(r^2 - (r - h)^2) = -22.36 mm; no piece runs along the 10 mm wall.
  const OffsetPath path(ProfileFromSpec("step:10"), kR);
  ASSERT_EQ(path.pieces().size(), 3u);
  EXPECT_TRUE(path.pieces()[1].is_arc);
  EXPECT_NEAR(path.Point(0.0).x(), -std::sqrt(kR * kR - 0.02 * 0.02), 1e-12);
  // The arc runs from where the wheel leaves the floor (sin φ = (r - h)/r) to the top.
  EXPECT_NEAR(path.pieces()[1].length_m, kR * std::acos(0.02 / kR), 1e-12);
}

TEST(OffsetPath, SlotNarrowerThanTheWheelIsBridged) {
  // A 40 mm slot: the wheel rolls over both edges and its centre dips only to
  // sqrt(r² - 20²) = 22.4 mm above the plate, in the middle of the slot.
  const OffsetPath path(ProfileFromSpec("poly:-300,0;0,0;0,-100;40,-100;40,0;300,0"), kR);
  ASSERT_EQ(path.pieces().size(), 4u);
  EXPECT_TRUE(path.pieces()[1].is_arc && path.pieces()[2].is_arc);
  const Eigen::Vector2d low = path.Point(path.pieces()[2].s_begin_m);
  EXPECT_NEAR(low.x(), 0.020, 1e-12);
  EXPECT_NEAR(low.y(), std::sqrt(kR * kR - 0.02 * 0.02), 1e-12);
}

TEST(Configuration, FlatPlateHasUnitRatiosOnBothMeasures) {
  const auto t = Table("flat");
  for (const auto& c : t.rows()) {
    EXPECT_NEAR(c.q_centre, 1.0, 1e-12);
    EXPECT_NEAR(c.q_motor, 1.0, 1e-12);
    EXPECT_NEAR(c.pitch_rad, 0.0, 1e-12);
    EXPECT_NEAR(c.s_front_m - c.s_rear_m, kA, 1e-12);
  }
}

TEST(Configuration, EveryRowKeepsTheWheelsOneShaftDistanceApartAndMovesContinuously) {
  for (const char* spec : kProfiles) {
    const OffsetPath path(ProfileFromSpec(spec), kR);
    const auto table = ConfigurationTable::Build(path, kA, 1e-4);
    const auto& rows = table.rows();
    for (size_t i = 0; i < rows.size(); ++i) {
      ASSERT_NEAR((path.Point(rows[i].s_front_m) - path.Point(rows[i].s_rear_m)).norm(), kA, 1e-12);
      // The rear may move fast only near a vertical tangent: at most sqrt(2 a h) per step.
      if (i > 0) {
        ASSERT_LE(std::abs(rows[i].s_rear_m - rows[i - 1].s_rear_m), std::sqrt(2 * kA * 1e-4));
      }
    }
    EXPECT_GE(rows.back().s_rear_m, path.s_last_feature_m()) << spec;
    EXPECT_NEAR(rows.front().s_front_m, 0.0, 1e-15);
  }
}

TEST(Configuration, ConcaveNinetyStartsAtMotorRatioThreeEighths) {
  const auto t = Table("concave:90");
  const auto& c = t.rows().front();
  EXPECT_NEAR(c.q_centre, 0.0, 1e-12);
  EXPECT_NEAR(c.q_motor, kR / (kA + kR), 1e-12);
  EXPECT_NEAR(c.q_motor, 0.375, 1e-12);
}

TEST(Configuration, ConcaveNinetyEndsAtMotorRatioEightThirdsThenOne) {
  const OffsetPath path(ProfileFromSpec("concave:90"), kR);
  // Front 1e-10 m short of a: the rear w = sqrt(2 a 1e-10) = 3.2 µm before the kink;
  // q_m = (a + r)/(w + r) there (first order in w).
  const auto near_end = ConfigurationTable::Build(path, kA, 1e-4, kA - 1e-10, kA - 1e-10);
  const double w = -near_end.rows()[0].s_rear_m;
  ASSERT_GT(w, 0.0);
  EXPECT_NEAR(near_end.rows()[0].q_motor, (kA + kR) / (w + kR), 1e-6);
  EXPECT_NEAR(near_end.rows()[0].q_motor, 8.0 / 3.0, 1e-3);
  EXPECT_GT(near_end.rows()[0].q_centre, 1e3);  // q_c -> infinity, q_m stays finite
  const auto t = Table("concave:90");
  for (const auto& c : t.rows()) {
    EXPECT_LE(c.q_motor, 8.0 / 3.0 + 1e-9);
    if (c.s_rear_m > 1e-9) {  // both wheels on the wall
      EXPECT_NEAR(c.q_motor, 1.0, 1e-12);
      EXPECT_NEAR(c.q_centre, 1.0, 1e-12);
    }
  }
}

TEST(Configuration, EachMotorTurnsThreePointTwoFourRadiansOverConcaveNinety) {
  const auto t = Table("concave:90");
  const auto& first = t.rows().front();
  // Front: from the kink to a up the wall; rear: from a before the kink to it.
  const double front = t.At(kA).motor_front_rad - first.motor_front_rad;
  const double rear = t.At(kA).motor_rear_rad - first.motor_rear_rad;
  EXPECT_NEAR(front, kA / kR + kPi / 2, 1e-3);  // 1.667 + 1.571 = 3.24, not 1.67
  EXPECT_NEAR(rear, kA / kR + kPi / 2, 1e-3);
  EXPECT_NEAR(front, 3.24, 0.005);
}

// The rear motor's rotation integrated from the commanded ratio, ∫ q_m dψ_front, equals
// the rear centre's path length / r + Δθ. Trapezoid rule over rows; within one row an
// integrand that is monotone errs by at most ½|Δψ_f||Δq_m|, which bounds the tolerance.
TEST(Configuration, TotalMotorRotationIsCentrePathOverRadiusPlusPitchChange) {
  for (const char* spec : kProfiles) {
    const auto t = Table(spec, 1e-4);
    const auto& rows = t.rows();
    double integral = 0.0, bound = 1e-12;
    for (size_t i = 1; i < rows.size(); ++i) {
      const double dpsi = rows[i].motor_front_rad - rows[i - 1].motor_front_rad;
      integral += 0.5 * (rows[i].q_motor + rows[i - 1].q_motor) * dpsi;
      bound += 0.5 * std::abs(dpsi) * std::abs(rows[i].q_motor - rows[i - 1].q_motor);
    }
    const double expected = (rows.back().s_rear_m - rows.front().s_rear_m) / kR +
                            (rows.back().pitch_rad - rows.front().pitch_rad);
    EXPECT_NEAR(integral, expected, bound) << spec;
    EXPECT_LT(bound, 0.01 * std::abs(expected) + 1e-9) << spec << ": test would be too loose";
  }
}

// Central differences of s_rear and pitch over rows, away from piece junctions (where
// the one-sided derivatives differ). Tolerance: the O(h²) error estimate from the same
// difference at 2h, |D(2h) - D(h)|, doubled, plus rounding.
TEST(Configuration, CentreRatioAndPitchRateAgreeWithFiniteDifferences) {
  for (const char* spec : kProfiles) {
    const double h = 1e-4;
    const OffsetPath path(ProfileFromSpec(spec), kR);
    const auto t = ConfigurationTable::Build(path, kA, h);
    const auto& rows = t.rows();
    auto straddles_junction = [&](double s0, double s1) {
      for (const auto& p : path.pieces()) {
        if (std::min(s0, s1) - h <= p.s_begin_m && p.s_begin_m <= std::max(s0, s1) + h) return true;
      }
      return false;
    };
    size_t checked = 0, loose = 0;
    for (size_t i = 2; i + 2 < rows.size(); ++i) {
      if (straddles_junction(rows[i - 2].s_front_m, rows[i + 2].s_front_m) ||
          straddles_junction(rows[i - 2].s_rear_m, rows[i + 2].s_rear_m)) {
        continue;
      }
      const double fd_q = (rows[i + 1].s_rear_m - rows[i - 1].s_rear_m) / (2 * h);
      const double fd_q2 = (rows[i + 2].s_rear_m - rows[i - 2].s_rear_m) / (4 * h);
      const double fd_th = (rows[i + 1].pitch_rad - rows[i - 1].pitch_rad) / (2 * h);
      const double fd_th2 = (rows[i + 2].pitch_rad - rows[i - 2].pitch_rad) / (4 * h);
      ++checked;
      loose += 2 * std::abs(fd_q2 - fd_q) > 1e-3;
      ASSERT_NEAR(fd_q, rows[i].q_centre, 1e-7 + 2 * std::abs(fd_q2 - fd_q))
          << spec << " at " << rows[i].s_front_m;
      ASSERT_NEAR(fd_th, rows[i].dpitch_ds_front, 1e-5 + 2 * std::abs(fd_th2 - fd_th))
          << spec << " at " << rows[i].s_front_m;
    }
    EXPECT_GT(checked, rows.size() * 9 / 10) << spec;
    // The error estimate is large only next to vertical tangents (end of concave 90°).
    EXPECT_LT(loose, checked / 10) << spec;
  }
}

TEST(Configuration, MotorRatioUsesDistancesFromTheInstantaneousCentreToTheContacts) {
  // q_m = (ds_b/r + dθ)/(ds_f/r + dθ) from the table's own q_c and dθ/ds.
  for (const char* spec : kProfiles) {
    const auto t = Table(spec);
    for (const auto& c : t.rows()) {
      if (std::abs(c.q_centre) > 1e3) continue;
      const double expected = (c.q_centre / kR + c.dpitch_ds_front) / (1 / kR + c.dpitch_ds_front);
      ASSERT_NEAR(c.q_motor, expected, 1e-9 * std::max(1.0, std::abs(expected))) << spec;
    }
  }
}

TEST(Configuration, ConvexTwoSeventyMotorsStopWhereTheCentreOfRotationCrossesAContact) {
  // Rear motor stops (q_m -> 0) as the front leaves the arc; the front motor stops
  // (q_m -> infinity) as the rear reaches it; neither runs backwards.
  const auto t = Table("convex:270", 1e-5);
  double q_min = 1e9, q_max = 0;
  for (const auto& c : t.rows()) {
    EXPECT_GE(c.q_motor, 0.0);
    q_min = std::min(q_min, c.q_motor);
    q_max = std::max(q_max, c.q_motor);
  }
  EXPECT_LT(q_min, 1e-3);
  EXPECT_GT(q_max, 1e3);
  const OffsetPath path(ProfileFromSpec("convex:270"), kR);
  const double arc_end = kR * kPi / 2;
  const auto at = ConfigurationTable::Build(path, kA, 1e-5, arc_end, arc_end);
  EXPECT_NEAR(at.rows()[0].q_motor, 0.0, 1e-9);
}

TEST(Configuration, AcuteConcaveEdgeFoldsAndIsReported) {
  // Interior angle 60°: the front reaches a height a above the rear's plate, over the
  // rear, at a/sin 60° = 57.7 mm up the wall while the rear is still on the floor.
  try {
    Table("poly:-300,0;0,0;-150,259.8076");
    FAIL() << "no fold reported";
  } catch (const ProfileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("poly:-300,0;0,0;-150,259.8076"), std::string::npos) << what;
    EXPECT_NE(what.find("folds at s_front = 57."), std::string::npos) << what;
  }
}

TEST(Configuration, LowTBarPocketFolds) {
  // A T-bar with a 100 mm web: the flange's underside is reached before the rear is
  // on the web and the robot would have to back up in the pocket.
  EXPECT_THROW(Table("poly:-300,0;0,0;0,100;-47,100;-47,108;53,108;53,100;6,100;6,0;306,0"),
               ProfileError);
  EXPECT_NO_THROW(Table("tprofile"));  // 200 mm web
}

TEST(ConfigurationTable, AtInterpolatesRowsAndIsStraightOutside) {
  const OffsetPath path(ProfileFromSpec("convex:270"), kR);
  const auto t = ConfigurationTable::Build(path, kA, 1e-4, -0.1, 0.2);
  const auto& rows = t.rows();
  EXPECT_NEAR(rows.front().s_rear_m, -0.15, 1e-12);
  const auto& r = rows[1234];
  EXPECT_EQ(t.At(r.s_front_m).q_motor, r.q_motor);
  const auto mid = t.At(r.s_front_m + 0.5e-4);
  EXPECT_NEAR(mid.q_motor, 0.5 * (r.q_motor + rows[1235].q_motor), 1e-12);
  const auto before = t.At(-0.5);
  EXPECT_NEAR(before.s_rear_m, -0.55, 1e-12);
  EXPECT_EQ(before.q_motor, 1.0);
  const auto after = t.At(1.0);
  EXPECT_NEAR(after.s_front_m - after.s_rear_m, rows.back().s_front_m - rows.back().s_rear_m,
              1e-12);
  EXPECT_NEAR(after.pitch_rad, -kPi / 2, 1e-9);
}

TEST(ConfigurationTable, FrontForRearInvertsTheTable) {
  const auto t = Table("iprofile");
  for (double s = -0.02; s < 0.2; s += 0.0037) {
    const auto c = t.At(s);
    EXPECT_NEAR(t.FrontForRear(c.s_rear_m), s, 1e-9) << s;
  }
}

TEST(ConfigurationTable, StartingAfterTheFirstFeatureFollowsTheSameRoot) {
  const OffsetPath path(ProfileFromSpec("triangle"), kR);
  const auto full = ConfigurationTable::Build(path, kA, 1e-4, 0.0, 0.4);
  const auto late = ConfigurationTable::Build(path, kA, 1e-4, 0.25, 0.3);
  EXPECT_NEAR(late.rows()[0].s_rear_m, full.At(0.25).s_rear_m, 1e-9);
}

TEST(ProfileSpec, BadSpecsAreRejectedWithTheReason) {
  for (const char* bad : {"concave:80", "convex:180", "convex:300", "iprofile:-1", "step:0",
                          "wiggly", "poly:0,0;0,10", "poly:0,0", "concave:abc", "flat:3"}) {
    try {
      ProfileFromSpec(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const ProfileError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace occ::kin
