// Feedforward controller, driven tick by tick with a scripted robot whose encoders move
// exactly as the rigid-body kinematics say (generated from the configuration table).
#include "feedforward/feedforward_controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "kinematics/closed_forms.h"
#include "kinematics/configuration.h"
#include "scripted_robot.h"

namespace occ::ff {
namespace {

struct RunResult {
  int ticks = 0, active_ticks = 0;
  bool finished = false;
  double max_ratio_error = 0.0;
};

// Drives the robot at kV from distance d before the edge until feedforward is idle
// again; checks every tick.
RunResult ScriptedRun(const std::string& kind, double gamma, double size, int direction) {
  const Obstacle o = Announcement(kind, gamma, size, 0.02, direction);
  ScriptedRobot robot(FeedforwardController::SpecOf(o), direction);
  FeedforwardController ff(Config());
  EXPECT_EQ(ff.Announce(o), "");
  RunResult res;
  const double s_end = robot.table.rows().back().s_front_m;
  for (int k = 0;; ++k) {
    const double s = -0.02 + kV * kDt * k;
    if (s > s_end + 0.02) break;
    const WheelState state = robot.At(s);
    const WheelSetpoints plan = Plan(direction * kV);
    const Output out = ff.Step(plan, &state, kDt);
    ++res.ticks;
    for (int i = 0; i < 4; ++i) {
      const double v = out.speeds.speed_m_s[i];
      EXPECT_TRUE(std::isfinite(v));
      EXPECT_LE(std::abs(v), kV * (1 + 1e-12)) << "above the plan at s " << s;
    }
    if (!out.status.active) {
      EXPECT_EQ(out.speeds.speed_m_s, plan.speed_m_s);
      if (res.active_ticks > 0) {
        res.finished = true;
        EXPECT_GE(s, s_end - kV * kDt);  // not before the rear passed the last feature
        break;
      }
      continue;
    }
    ++res.active_ticks;
    const auto [front, rear] = KinematicLeft(out, direction);
    // The geometry's motor ratio here. Where q_m steps (a concave kink) a tick may land
    // on the kink itself, and rounding decides the side: accept either within 1 nm.
    double err = 1e9, q = 0.0;
    for (double ds : {0.0, -1e-9, 1e-9}) {
      const double qi = robot.table.At(s + ds).q_motor;
      // Follower / leader, so that q_m -> 0 and q_m -> infinity are both well conditioned.
      const double e =
          std::abs(qi) <= 1.0 ? std::abs(rear / front - qi) : std::abs(front / rear - 1.0 / qi);
      if (e < err) {
        err = e;
        q = qi;
      }
    }
    res.max_ratio_error = std::max(res.max_ratio_error, err);
    if (q >= 0.0) {  // both motors turn the planned way unless the geometry reverses one
      for (double v : out.speeds.speed_m_s) EXPECT_GE(direction * v, -1e-15) << "at s " << s;
    }
    EXPECT_LE(err, 1e-6) << kind << " at s " << s << " q_m " << q;
    EXPECT_NEAR(out.status.cam_error_m, 0.0, 1e-9);
    EXPECT_NEAR(direction > 0 ? out.status.q_motor_profile : 1 / out.status.q_motor_profile, q,
                1e-9 * std::max(1.0, q));
  }
  return res;
}

TEST(Feedforward, ScriptedConcaveNinetyCommandsMotorRatioAndNeverExceedsThePlan) {
  const RunResult r = ScriptedRun("concave", 90, 0, 1);
  EXPECT_TRUE(r.finished);
  EXPECT_GT(r.active_ticks, 3000);  // 20 mm approach + 50 mm edge at 10 mm/s, 500 Hz
}

TEST(Feedforward, ScriptedConvexTwoSeventyHandsTheLeadToTheFasterPair) {
  const RunResult r = ScriptedRun("convex", 270, 0, 1);
  EXPECT_TRUE(r.finished);
}

TEST(Feedforward, ScriptedIProfileFollowsMotorRatio) {
  const RunResult r = ScriptedRun("iprofile", 0, 0.010, 1);
  EXPECT_TRUE(r.finished);
}

TEST(Feedforward, ThinPlateWhereOneMotorMustTurnBackwardsStaysBounded) {
  // Over a 0.5 mm plate end q_m < 0 for a while (the follower turns backwards) and
  // |q_m| reaches hundreds: the faster pair leads by magnitude.
  const RunResult r = ScriptedRun("iprofile", 0, 0.0005, 1);
  EXPECT_TRUE(r.finished);
}

TEST(Feedforward, DrivingBackwardsTheRearPairLeadsIntoTheEdge) {
  for (const char* kind : {"concave", "convex"}) {
    const RunResult r = ScriptedRun(kind, std::string(kind) == "concave" ? 90 : 270, 0, -1);
    EXPECT_TRUE(r.finished) << kind;
  }
  EXPECT_TRUE(ScriptedRun("iprofile", 0, 0.010, -1).finished);
}

TEST(Feedforward, LeaderIsThePairWhoseMotorsTurnFaster) {
  const Obstacle o = Announcement("convex", 270, 0, 0.0);
  ScriptedRobot robot("convex:270", 1);
  FeedforwardController ff(Config());
  ASSERT_EQ(ff.Announce(o), "");
  int front_ticks = 0, rear_ticks = 0;
  for (double s = 0.0; s < 0.09; s += kV * kDt) {
    const WheelState st = robot.At(s);
    const Output out = ff.Step(Plan(kV), &st, kDt);
    if (!out.status.active) break;
    const double q = robot.table.At(s).q_motor;
    EXPECT_EQ(out.status.leader, std::abs(q) <= 1.0 ? 0 : 1) << s;
    (out.status.leader == 0 ? front_ticks : rear_ticks)++;
    // The leader keeps the planned speed.
    EXPECT_EQ(out.speeds.speed_m_s[out.status.leader == 0 ? kFL : kRL], kV);
  }
  EXPECT_GT(front_ticks, 100);
  EXPECT_GT(rear_ticks, 100);
}

TEST(Feedforward, ConcaveKinkStepsAreBlendedOverTheSmoothingTime) {
  const double smoothing = 0.010;
  const Obstacle o = Announcement("concave", 90, 0, 0.01);
  ScriptedRobot robot("concave:90", 1);
  FeedforwardController ff(Config(Mode::kExact, smoothing));
  ASSERT_EQ(ff.Announce(o), "");
  double last_q = 1.0, last_rear = 1.0, last_front = 1.0, since_step_s = 1e9;
  int steps = 0, exact_ticks = 0;
  for (double s = -0.01; s < 0.07; s += kV * kDt) {
    const WheelState st = robot.At(s);
    const Output out = ff.Step(Plan(kV), &st, kDt);
    if (!out.status.active) break;
    const double q = robot.table.At(s).q_motor;
    const double front = out.speeds.speed_m_s[kFL] / kV, rear = out.speeds.speed_m_s[kRL] / kV;
    // A step of the normalised target within one tick: the kinks (1 -> 3/8, then
    // 8/3 -> 1) and the steepest last ticks before the rear reaches the kink.
    auto norm = [](double qq) {
      return qq <= 1.0 ? std::make_pair(1.0, qq) : std::make_pair(1 / qq, 1.0);
    };
    const auto n_now = norm(q), n_last = norm(last_q);
    if (std::max(std::abs(n_now.first - n_last.first), std::abs(n_now.second - n_last.second)) >
        0.02) {
      steps += since_step_s > smoothing + kDt;  // a new blend window
      since_step_s = 0.0;
    }
    // The commanded (normalised) set-points move by at most the largest step (5/8)
    // spread over the smoothing time per tick, plus the profile's own change.
    EXPECT_LE(std::abs(rear - last_rear), 0.625 * kDt / smoothing + 0.02) << s;
    EXPECT_LE(std::abs(front - last_front), 0.625 * kDt / smoothing + 0.02) << s;
    EXPECT_LE(std::max(front, rear), 1.0 + 1e-12);
    if (since_step_s > smoothing + kDt) {  // outside the blend: exact again
      const double err = q <= 1.0 ? std::abs(rear / front - q) : std::abs(front / rear - 1 / q);
      EXPECT_LE(err, 1e-6) << s;
      ++exact_ticks;
    }
    since_step_s += kDt;
    last_q = q;
    last_rear = rear;
    last_front = front;
  }
  EXPECT_EQ(steps, 2);           // the front's kink, the rear's kink
  EXPECT_GT(exact_ticks, 2900);  // of ~3000 ticks
}

TEST(Feedforward, ElectronicCamRemovesFollowerErrorWithBoundedCorrection) {
  // After the first tick (which takes the encoder reference) the rear, the follower on
  // the straight approach, jumps 2 mm of rotation ahead. The plant integrates the cam's
  // correction into that error: w' = v_rear_cmd - v_rear_ideal (= kV, q_m = 1 here).
  const Obstacle o = Announcement("concave", 135, 0, 0.1);
  ScriptedRobot robot("concave:135", 1);
  const FeedforwardConfig cfg = Config();
  FeedforwardController ff(cfg);
  ASSERT_EQ(ff.Announce(o), "");
  double s = -0.1;
  WheelState st = robot.At(s);
  ASSERT_NEAR(ff.Step(Plan(kV), &st, kDt).status.cam_error_m, 0.0, 1e-12);
  robot.rear_windup_m = 0.002;
  for (int k = 0; k < 1000; ++k) {  // 2 s, 20 mm, all on the first plate
    s += kV * kDt;
    st = robot.At(s);
    const Output out = ff.Step(Plan(kV), &st, kDt);
    ASSERT_TRUE(out.status.active);
    EXPECT_NEAR(out.status.cam_error_m, robot.rear_windup_m, 1e-9);
    const double rate = out.speeds.speed_m_s[kRL] - kV;
    EXPECT_LE(std::abs(rate), cfg.cam_max_fraction * kV + 1e-15);  // bounded
    EXPECT_LE(out.speeds.speed_m_s[kRL], kV);                      // never above the plan
    robot.rear_windup_m += rate * kDt;
  }
  // Saturated at 0.2 * 10 mm/s until k*w < 2 mm/s (w = 0.4 mm, after 0.8 s), then
  // e^{-5 t}: 0.4 mm * e^{-5 * 1.2} = 1 µm after 2 s.
  EXPECT_LT(std::abs(robot.rear_windup_m), 2e-6);
  EXPECT_GT(std::abs(robot.rear_windup_m), 0.0);
}

TEST(Feedforward, ThesisTimeModeFollowsEquationB2FromTheEdgeByTime) {
  const double g = 135.0 * kPi / 180.0;
  const Obstacle o = Announcement("concave", 135, 0, 0.01);
  ScriptedRobot robot("concave:135", 1);
  FeedforwardController ff(Config(Mode::kThesisTime));
  ASSERT_EQ(ff.Announce(o), "");
  int started = -1, k = 0;
  for (double s = -0.01; s < 0.1; s += kV * kDt, ++k) {
    const WheelState st = robot.At(s);
    const Output out = ff.Step(Plan(kV), &st, kDt);
    if (out.status.phase == "approach") {
      EXPECT_EQ(out.speeds.speed_m_s[kRL], kV);
      continue;
    }
    if (!out.status.active) {
      EXPECT_GT(started, 0);
      // fefoconc stops at t = a / v.
      EXPECT_NEAR((k - started) * kDt, kA / kV, 1.5 * kDt);
      return;
    }
    if (started < 0) started = k;
    const double t = (k - started) * kDt;
    EXPECT_EQ(out.speeds.speed_m_s[kFL], kV);  // front leads
    EXPECT_NEAR(out.speeds.speed_m_s[kRL], kV * kin::thesis::ConcaveRatio(g, kA, kV * t), 1e-12);
  }
  FAIL() << "thesis-time never finished";
}

TEST(Feedforward, ThesisTimeModeRunsTheSixIProfilePhasesAndSwitchesTheLeadAtHalftime) {
  const Obstacle o = Announcement("iprofile", 0, 0.010, 0.0);
  ScriptedRobot robot("iprofile:10", 1);
  FeedforwardController ff(Config(Mode::kThesisTime));
  ASSERT_EQ(ff.Announce(o), "");
  const auto p = kin::thesis::IProfilePhaseTravel(kA, kR, 0.010);
  int last_phase = 0, k = 0;
  double t_end = -1;
  for (double s = 0.0; s < 0.3; s += kV * kDt, ++k) {
    const WheelState st = robot.At(s);
    const Output out = ff.Step(Plan(kV), &st, kDt);
    if (!out.status.active) {
      t_end = k * kDt;
      break;
    }
    const int phase = std::stoi(out.status.phase.substr(6));
    EXPECT_GE(phase, last_phase);
    last_phase = phase;
    EXPECT_EQ(out.status.leader, phase <= 3 ? 0 : 1);  // B.14: rear leads after t3
    for (double v : out.speeds.speed_m_s) EXPECT_LE(v, 3.0 * kV + 1e-15);
  }
  EXPECT_EQ(last_phase, 6);
  EXPECT_NEAR(t_end, p.x6 / kV, 1.5 * kDt);  // t6 = 2 t3
}

TEST(Feedforward, ThesisTravelModeCountsLeadingMotorRevolutions) {
  // Discretised by revolutions: x = motor rotation * r, which over an edge includes
  // r * Δθ, so it runs ahead of the true travel.
  const double g = 1.5 * kPi;
  const Obstacle o = Announcement("convex", 270, 0, 0.0);
  ScriptedRobot robot("convex:270", 1);
  FeedforwardController ff(Config(Mode::kThesisTravel));
  ASSERT_EQ(ff.Announce(o), "");
  double psi0 = 0;
  bool first = true;
  int checked = 0;
  for (double s = 0.0; s < 0.04; s += kV * kDt) {
    const WheelState st = robot.At(s);
    const Output out = ff.Step(Plan(kV), &st, kDt);
    if (first) psi0 = st.angle_rad[kFL];
    first = false;
    const double x = (st.angle_rad[kFL] - psi0) * kR;  // front leads in phases 1-2
    const auto sch = kin::thesis::Schedule(kin::thesis::Edge::kConvex, g, 0, kA, kR, x);
    if (!sch.front_leads) break;
    EXPECT_NEAR(out.speeds.speed_m_s[kRL], kV * std::min(sch.follower_ratio, 3.0), 1e-12) << s;
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

TEST(Feedforward, BadAnnouncementsAreRejectedAndThePlanPassesThrough) {
  FeedforwardController ff(Config());
  const struct {
    Obstacle o;
    const char* reason;
  } cases[] = {
      {Announcement("wall", 90, 0, 0.1), "unknown kind 'wall'"},
      {Announcement("concave", 80, 0, 0.1), "outside [90, 180)"},
      {Announcement("convex", 300, 0, 0.1), "outside (180, 270]"},
      {Announcement("concave", 90, 0, std::nan("")), "non-finite"},
      {Announcement("concave", 90, 0, -0.1), "distance_m"},
      {Announcement("concave", 90, 0, 0.1, 0), "direction"},
      {Announcement("step", 0, 0, 0.1), "step needs a height"},
      {Announcement("spec", 0, 0, 0.1), "without a spec"},
  };
  for (const auto& c : cases) {
    const std::string why = ff.Announce(c.o);
    EXPECT_NE(why.find(c.reason), std::string::npos) << "got: '" << why << "'";
  }
  Obstacle fold = Announcement("spec", 0, 0, 0.1);
  fold.spec = "poly:-300,0;0,0;-150,259.8";
  EXPECT_NE(ff.Announce(fold).find("folds"), std::string::npos);
  // A network-supplied profile is bounded: a 2 km plate would need 20 M table rows (~6 s and
  // ~1.3 GB inside the LCM handler); refused by its size before anything is built, as is
  // an oversized SPEC text.
  Obstacle huge = Announcement("spec", 0, 0, 0.1);
  huge.spec = "poly:-300,0;0,0;2000000,0";
  EXPECT_NE(ff.Announce(huge).find("more than max_table_rows 50000"), std::string::npos);
  huge.spec = "poly:" + std::string(5000, '0');
  EXPECT_NE(ff.Announce(huge).find("more than 4096"), std::string::npos);
  EXPECT_FALSE(ff.active());
  ScriptedRobot robot("flat", 1);
  const WheelState st = robot.At(0);
  const WheelSetpoints plan = Plan(0.007);
  const Output out = ff.Step(plan, &st, kDt);
  EXPECT_EQ(out.speeds.speed_m_s, plan.speed_m_s);
  EXPECT_FALSE(out.status.active);
  // One at a time: a second announcement while crossing is rejected.
  ASSERT_EQ(ff.Announce(Announcement("concave", 90, 0, 0.1)), "");
  EXPECT_NE(ff.Announce(Announcement("convex", 270, 0, 0.1)).find("still being crossed"),
            std::string::npos);
  // The thesis modes know concave, convex and I-profiles only.
  FeedforwardController thesis(Config(Mode::kThesisTime));
  EXPECT_NE(thesis.Announce(Announcement("step", 0, 0.05, 0.1)).find("thesis-time"),
            std::string::npos);
}

TEST(Feedforward, NonFinitePlanIsReplacedByAStopAndInvalidStatePassesThePlan) {
  FeedforwardController ff(Config());
  ASSERT_EQ(ff.Announce(Announcement("concave", 90, 0, 0.05)), "");
  WheelSetpoints bad = Plan(kV);
  bad.speed_m_s[2] = std::nan("");
  ScriptedRobot robot("concave:90", 1);
  WheelState st = robot.At(-0.05);
  Output out = ff.Step(bad, &st, kDt);
  EXPECT_TRUE(out.plan_rejected);
  EXPECT_FALSE(out.speeds.enable);
  for (double v : out.speeds.speed_m_s) EXPECT_EQ(v, 0.0);
  st.valid[1] = false;
  out = ff.Step(Plan(kV), &st, kDt);
  EXPECT_TRUE(out.state_unusable);
  EXPECT_EQ(out.speeds.speed_m_s, Plan(kV).speed_m_s);
  out = ff.Step(Plan(kV), nullptr, kDt);
  EXPECT_TRUE(out.state_unusable);
  EXPECT_TRUE(ff.active());
}

TEST(Feedforward, BackingOffBeforeTheEdgeCancelsTheCrossing) {
  FeedforwardConfig cfg = Config();
  FeedforwardController ff(cfg);
  ASSERT_EQ(ff.Announce(Announcement("concave", 90, 0, 0.05)), "");
  ScriptedRobot robot("concave:90", 1);
  WheelState st = robot.At(-0.05);
  EXPECT_TRUE(ff.Step(Plan(kV), &st, kDt).status.active);
  st = robot.At(-0.05 - cfg.abort_backoff_m - 0.001);
  const Output out = ff.Step(Plan(-kV), &st, kDt);
  EXPECT_EQ(out.status.phase, "aborted");
  EXPECT_FALSE(ff.active());
}

}  // namespace
}  // namespace occ::ff
