// Cancels and corrections of the active crossing (Obstacle::revises), driven tick by tick
// with the scripted robot: the set-points hand over from the last commanded ones to the
// plan or to the corrected crossing within the smoothing time, each tick by at most
// dt / smoothing_s of the gap at the start (plus the target's own change).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "feedforward/feedforward_controller.h"
#include "scripted_robot.h"

namespace occ::ff {
namespace {

constexpr double kSmoothing = 0.010;  // 5 ticks of kDt
constexpr int kHandoverTicks = 6;     // smoothing_s / dt, plus one tick of rounding

Obstacle Operator(Obstacle o, int64_t seq) {
  o.source = "operator";
  o.seq = seq;
  return o;
}

Obstacle Cancel(int64_t names, const std::string& source = "operator") {
  Obstacle o;
  o.source = source;
  o.kind = "cancel";
  o.seq = 100;
  o.revises = true;
  o.revises_seq = names;
  return o;
}

Obstacle Correction(const Obstacle& o, int64_t seq, int64_t names) {
  Obstacle c = Operator(o, seq);
  c.revises = true;
  c.revises_seq = names;
  return c;
}

using Norm = std::array<double, 4>;  // set-points / plan, physical wheels

// The normalised set-points the geometry asks for at s (front centre, driving forward).
Norm Ideal(const ScriptedRobot& robot, double s) {
  const double q = robot.table.At(s).q_motor;
  const double front = std::abs(q) <= 1.0 ? 1.0 : 1.0 / q, rear = std::abs(q) <= 1.0 ? q : 1.0;
  Norm n{};
  n[kFL] = n[kFR] = front;
  n[kRR] = n[kRL] = rear;
  return n;
}

// A robot driven forward at kV through one controller; `s` is the true front-centre
// travel from the edge start at the next tick.
struct Drive {
  ScriptedRobot robot;
  FeedforwardController ff;
  double s;
  Norm last{1.0, 1.0, 1.0, 1.0};  // the last output's normalised set-points
  double max_change = 0.0;        // largest per-tick change of one of them so far

  Drive(const std::string& spec, double s0, double smoothing_s = kSmoothing,
        Mode mode = Mode::kExact)
      : robot(spec, 1), ff(Config(mode, smoothing_s)), s(s0) {}

  Output Tick() {
    const WheelState st = robot.At(s);
    const Output out = ff.Step(Plan(kV), &st, kDt);
    for (int w = 0; w < 4; ++w) {
      const double n = out.speeds.speed_m_s[w] / kV;
      max_change = std::max(max_change, std::abs(n - last[w]));
      last[w] = n;
    }
    s += kV * kDt;
    return out;
  }
};

// Largest per-tick change of a normalised set-point while an uncancelled crossing is
// active (its kink blends, its arc).
double UncancelledMaxChange(const std::string& kind, double gamma) {
  const Obstacle o = Operator(Announcement(kind, gamma, 0, 0.01), 5);
  Drive d(FeedforwardController::SpecOf(o), -0.01);
  EXPECT_EQ(d.ff.Announce(o), "");
  double max_change = 0.0;
  while (d.Tick().status.active) max_change = d.max_change;
  return max_change;
}

struct Return {
  double max_change = 0.0;  // largest per-tick change of a normalised set-point
  double bound = 0.0;       // max over wheels of |gap| * dt / smoothing_s
  int ticks = 0;            // ticks until the set-points are the plan
};

// Cancels seq `names` now and drives on until the phase leaves "cancelled": every tick
// each set-point moves by at most dt / smoothing_s of its gap to the plan.
Return CancelAndReturn(Drive& d, int64_t names) {
  const Norm start = d.last;
  EXPECT_EQ(d.ff.Announce(Cancel(names)), "");
  EXPECT_FALSE(d.ff.active());
  Return r;
  for (int w = 0; w < 4; ++w)
    r.bound = std::max(r.bound, std::abs(start[w] - 1.0) * kDt / kSmoothing);
  for (int k = 1; k < 100; ++k) {
    const Norm before = d.last;
    const Output out = d.Tick();
    for (int w = 0; w < 4; ++w) {
      const double change = std::abs(d.last[w] - before[w]);
      EXPECT_LE(change, std::abs(start[w] - 1.0) * kDt / kSmoothing + 1e-12) << "tick " << k;
      r.max_change = std::max(r.max_change, change);
    }
    EXPECT_FALSE(out.status.active);
    if (r.ticks == 0 && out.speeds.speed_m_s == Plan(kV).speed_m_s) r.ticks = k;
    if (out.status.phase != "cancelled") {
      EXPECT_EQ(out.status.phase, "idle");
      EXPECT_EQ(out.speeds.speed_m_s, Plan(kV).speed_m_s);
      return r;
    }
  }
  ADD_FAILURE() << "still cancelled after 100 ticks";
  return r;
}

TEST(FeedforwardRevise, CancelMidCrossingReturnsToThePlanWithinTheSmoothingTime) {
  const struct {
    const char* kind;
    double gamma, cancel_at_s;
  } cases[] = {{"concave", 90, 0.005}, {"convex", 270, 0.01}};
  for (const auto& c : cases) {
    const Obstacle o = Operator(Announcement(c.kind, c.gamma, 0, 0.01), 5);
    Drive d(FeedforwardController::SpecOf(o), -0.01);
    ASSERT_EQ(d.ff.Announce(o), "");
    d.Tick();
    d.robot.rear_windup_m = 0.0005;  // the cam corrects the follower (saturated, 20 %)
    while (d.s < c.cancel_at_s) ASSERT_TRUE(d.Tick().status.active);
    const Norm start = d.last;
    const Return r = CancelAndReturn(d, 5);
    EXPECT_GE(r.bound, 0.05) << c.kind << ": the cancel comes far from the plan";
    EXPECT_LE(r.max_change, r.bound + 1e-12) << c.kind;
    EXPECT_GE(r.ticks, 1);
    EXPECT_LE(r.ticks, kHandoverTicks) << c.kind;
    std::printf(
        "%s %g: cancelled at s %.4f m from rear %.4f: largest per-tick change %.4f "
        "(bound gap*dt/smoothing %.4f; uncancelled crossing %.4f), plan after %d ticks\n",
        c.kind, c.gamma, c.cancel_at_s, start[kRL], r.max_change, r.bound,
        UncancelledMaxChange(c.kind, c.gamma), r.ticks);
  }
}

TEST(FeedforwardRevise, CancelInAThesisModeReturnsAlikeAndWithoutSmoothingSteps) {
  Drive thesis("concave:135", -0.005, kSmoothing, Mode::kThesisTime);
  ASSERT_EQ(thesis.ff.Announce(Operator(Announcement("concave", 135, 0, 0.005), 5)), "");
  while (thesis.s < 0.02) ASSERT_TRUE(thesis.Tick().status.active);
  ASSERT_LT(thesis.last[kRL], 0.95);
  const Return r = CancelAndReturn(thesis, 5);
  EXPECT_LE(r.ticks, kHandoverTicks);
  // smoothing_s = 0: the plan at the next tick, which is labelled "cancelled".
  Drive stepping("concave:90", -0.01, 0.0);
  ASSERT_EQ(stepping.ff.Announce(Operator(Announcement("concave", 90, 0, 0.01), 5)), "");
  while (stepping.s < 0.005) stepping.Tick();
  ASSERT_EQ(stepping.ff.Announce(Cancel(5)), "");
  Output out = stepping.Tick();
  EXPECT_EQ(out.status.phase, "cancelled");
  EXPECT_EQ(out.speeds.speed_m_s, Plan(kV).speed_m_s);
  EXPECT_EQ(stepping.Tick().status.phase, "idle");
}

TEST(FeedforwardRevise, CancelNamingNoActiveAnnouncementIsRefusedAndTheCrossingGoesOn) {
  const Obstacle o = Operator(Announcement("concave", 90, 0, 0.01), 5);
  Drive d("concave:90", -0.01), twin("concave:90", -0.01);
  ASSERT_EQ(d.ff.Announce(o), "");
  ASSERT_EQ(twin.ff.Announce(o), "");
  for (int k = 0; k < 600; ++k) {  // 12 mm on: the front 2 mm up the wall
    d.Tick();
    twin.Tick();
  }
  EXPECT_EQ(d.ff.Announce(Cancel(7)),
            "cancel of operator seq 7: no such active announcement (active: operator seq 5)");
  EXPECT_EQ(d.ff.Announce(Cancel(5, "detector")),
            "cancel of detector seq 5: no such active announcement (active: operator seq 5)");
  Obstacle unrevised = Cancel(5);
  unrevised.revises = false;
  EXPECT_NE(d.ff.Announce(unrevised).find("without revises"), std::string::npos);
  EXPECT_TRUE(d.ff.active());
  for (;;) {
    const Output a = d.Tick(), b = twin.Tick();
    ASSERT_EQ(a.speeds.speed_m_s, b.speeds.speed_m_s);
    ASSERT_EQ(a.status.phase, b.status.phase);
    ASSERT_EQ(a.status.s_front_m, b.status.s_front_m);
    if (!b.status.active) break;
  }
  FeedforwardController idle(Config());
  EXPECT_EQ(idle.Announce(Cancel(5)),
            "cancel of operator seq 5: no such active announcement (none active)");
}

TEST(FeedforwardRevise, CorrectionBeforeArmingSimplyReplacesTheAnnouncement) {
  Drive d("convex:270", -0.01), twin("convex:270", -0.01);
  ASSERT_EQ(d.ff.Announce(Operator(Announcement("convex", 270, 0, 0.03), 5)), "");
  ASSERT_EQ(d.ff.Announce(Correction(Announcement("convex", 270, 0, 0.01), 6, 5)), "");
  ASSERT_EQ(twin.ff.Announce(Operator(Announcement("convex", 270, 0, 0.01), 6)), "");
  for (int k = 0;; ++k) {
    const Output a = d.Tick(), b = twin.Tick();
    EXPECT_EQ(a.status.phase, k == 0 ? "corrected" : b.status.phase);
    ASSERT_EQ(a.speeds.speed_m_s, b.speeds.speed_m_s) << k;
    ASSERT_EQ(a.status.s_front_m, b.status.s_front_m);
    if (!b.status.active) break;
  }
}

// The edge really begins 30 mm ahead; it was announced 5 mm ahead. 25 mm on, the
// feedforward believes its front 20 mm along the arc; the operator corrects: 5 mm from now.
TEST(FeedforwardRevise, CorrectionAfterArmingFollowsTheNewDistanceWithoutAStep) {
  Drive d("convex:270", -0.03);
  ASSERT_EQ(d.ff.Announce(Operator(Announcement("convex", 270, 0, 0.005), 5)), "");
  Output out;
  while (d.s < -0.005) out = d.Tick();
  ASSERT_EQ(out.status.phase, "crossing");  // the wrong crossing is under way
  const Norm start = d.last;
  const Norm target = Ideal(d.robot, d.s);
  double bound = 0.0;
  for (int w = 0; w < 4; ++w) bound = std::max(bound, std::abs(start[w] - target[w]));
  ASSERT_GT(bound, 0.05) << "the correction must change the set-points";
  bound *= kDt / kSmoothing;
  ASSERT_EQ(d.ff.Announce(Correction(Announcement("convex", 270, 0, -d.s), 6, 5)), "");
  double max_change = 0.0, s_crossing = 1.0;
  Norm target_before = target;
  for (int k = 1;; ++k) {
    const double s = d.s;
    const Norm before = d.last, ideal = Ideal(d.robot, s);
    out = d.Tick();
    ASSERT_LT(k, 20000);
    if (!out.status.active) break;
    EXPECT_EQ(out.status.phase, k == 1 ? "corrected" : (s < 0.0 ? "approach" : "crossing"));
    if (out.status.phase == "crossing" && s_crossing > 0.5) s_crossing = s;
    EXPECT_NEAR(out.status.s_front_m, s, 1e-6) << k;  // counted from the correction
    for (int w = 0; w < 4; ++w) {
      const double change = std::abs(d.last[w] - before[w]);
      if (k <= kHandoverTicks) {
        EXPECT_LE(change, bound + std::abs(ideal[w] - target_before[w]) + 1e-9) << k;
        max_change = std::max(max_change, change);
      } else {
        EXPECT_NEAR(d.last[w], ideal[w], 1e-6) << "at s " << s;  // exact again
      }
    }
    target_before = ideal;
  }
  EXPECT_GE(d.s, d.robot.table.rows().back().s_front_m);  // finished where the edge ends
  EXPECT_NEAR(s_crossing, 0.0, kV * kDt);
  std::printf(
      "correction after arming: gap %.4f, largest per-tick change %.4f (bound "
      "gap*dt/smoothing %.4f plus the profile's own change)\n",
      bound * kSmoothing / kDt, max_change, bound);
}

TEST(FeedforwardRevise, InvalidCorrectionIsRefusedAndTheOldCrossingGoesOn) {
  const Obstacle o = Operator(Announcement("concave", 90, 0, 0.01), 5);
  Drive d("concave:90", -0.01), twin("concave:90", -0.01);
  ASSERT_EQ(d.ff.Announce(o), "");
  ASSERT_EQ(twin.ff.Announce(o), "");
  for (int k = 0; k < 300; ++k) {
    d.Tick();
    twin.Tick();
  }
  Obstacle other_source = Correction(Announcement("concave", 90, 0, 0.01), 6, 5);
  other_source.source = "detector";
  const struct {
    Obstacle o;
    const char* reason;
  } cases[] = {
      {Correction(Announcement("concave", 200, 0, 0.01), 6, 5), "outside [90, 180)"},
      {Correction(Announcement("concave", 90, 0, 5.0), 6, 5), "distance_m = 5 outside"},
      {Correction(Announcement("wall", 90, 0, 0.01), 6, 5), "unknown kind 'wall'"},
      {Correction(Announcement("concave", 90, 0, 0.01, -1), 6, 5), "keeps the direction"},
      {Correction(Announcement("concave", 90, 0, 0.01), 6, 9),
       "correction of operator seq 9: no such active announcement (active: operator seq 5)"},
      {other_source, "correction of detector seq 5: no such active announcement"},
  };
  for (const auto& c : cases) {
    const std::string why = d.ff.Announce(c.o);
    EXPECT_NE(why.find(c.reason), std::string::npos) << "got: '" << why << "'";
  }
  for (;;) {
    const Output a = d.Tick(), b = twin.Tick();
    ASSERT_EQ(a.speeds.speed_m_s, b.speeds.speed_m_s);
    ASSERT_EQ(a.status.phase, b.status.phase);
    if (!b.status.active) break;
  }
}

TEST(FeedforwardRevise, RevisionsMayNameTheOriginalSeqOrAnyAcceptedCorrection) {
  FeedforwardController ff(Config(Mode::kExact, kSmoothing));
  ASSERT_EQ(ff.Announce(Operator(Announcement("concave", 90, 0, 0.05), 5)), "");
  EXPECT_EQ(ff.Announce(Correction(Announcement("concave", 90, 0, 0.04), 6, 5)), "");
  EXPECT_EQ(ff.Announce(Correction(Announcement("concave", 120, 0, 0.04), 7, 5)), "");
  EXPECT_NE(ff.Announce(Correction(Announcement("concave", 20, 0, 0.04), 8, 7)), "");
  EXPECT_EQ(ff.Announce(Cancel(8)),
            "cancel of operator seq 8: no such active announcement (active: operator seq 5, "
            "corrected as seq 6, 7)");
  EXPECT_EQ(ff.Announce(Cancel(6)), "");
  EXPECT_FALSE(ff.active());
}

TEST(FeedforwardRevise, NewAnnouncementWhileCrossingIsStillRefused) {
  Drive d("concave:90", -0.01);
  ASSERT_EQ(d.ff.Announce(Operator(Announcement("concave", 90, 0, 0.01), 5)), "");
  while (d.s < 0.005) d.Tick();
  const std::string why = d.ff.Announce(Operator(Announcement("convex", 270, 0, 0.1), 6));
  EXPECT_NE(why.find("(seq 5) is still being crossed"), std::string::npos) << why;
  EXPECT_TRUE(d.ff.active());
  // After a cancel the slot is free, even while the set-points are still returning: the
  // new crossing takes over from the returning command without a step. Its target is what
  // a fresh controller without smoothing commands for the same announcement and robot.
  ASSERT_EQ(d.ff.Announce(Cancel(5)), "");
  d.Tick();
  const Norm start = d.last;
  const Obstacle next = Operator(Announcement("concave", 90, 0, 0.0), 6);
  ASSERT_EQ(d.ff.Announce(next), "");
  Drive target("concave:90", d.s, 0.0);
  ASSERT_EQ(target.ff.Announce(next), "");
  Norm gap{}, target_before{};
  for (int k = 1; k <= kHandoverTicks + 2; ++k) {
    const Norm before = d.last;
    EXPECT_TRUE(d.Tick().status.active);
    target.Tick();
    for (int w = 0; w < 4; ++w) {
      if (k == 1) {
        gap[w] = start[w] - target.last[w];
        target_before[w] = target.last[w];
      }
      EXPECT_LE(
          std::abs(d.last[w] - before[w]),
          std::abs(gap[w]) * kDt / kSmoothing + std::abs(target.last[w] - target_before[w]) + 1e-9)
          << "tick " << k;
      if (k > kHandoverTicks) {
        EXPECT_NEAR(d.last[w], target.last[w], 1e-9);
      }
    }
    target_before = target.last;
  }
  EXPECT_GT(std::abs(gap[kRL]), 0.05);
}

}  // namespace
}  // namespace occ::ff
