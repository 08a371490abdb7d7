#include "feedback/feedback_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace occ::feedback {
namespace {

constexpr int64_t kTickUs = 2000;  // 500 Hz

Config TestConfig() {
  Config c;
  c.rotor_inertia_wheel_kg_m2 = 0.0;
  c.filter_hz = 1000.0;  // nearly unfiltered, so sign tests read the torques directly
  return c;
}

WheelState State(int64_t tick, std::array<double, 4> torque, double speed = 0.01) {
  WheelState s;
  s.utime = tick * kTickUs;
  s.seq = tick;
  s.torque_nm = torque;
  s.speed_m_s = {speed, speed, speed, speed};
  s.valid = {true, true, true, true};
  return s;
}

WheelSetpoints Plan(int64_t tick, double v) {
  WheelSetpoints p;
  p.utime = tick * kTickUs;
  p.seq = tick;
  p.speed_m_s = {v, v, v, v};
  p.enable = true;
  return p;
}

// Runs `ticks` ticks with constant torques; returns the last output.
WheelSetpoints Hold(FeedbackController* fb, std::array<double, 4> torque, double v, int ticks,
                    Status* st) {
  WheelSetpoints out;
  for (int64_t k = 0; k < ticks; ++k) {
    fb->OnWheelState(State(k, torque, v));
    out = fb->Step(Plan(k, v), st);
  }
  return out;
}

TEST(FeedbackDefault, EqualFrontAndRearTorquesLeaveThePlanUnchanged) {
  FeedbackController fb(TestConfig());
  Status st;
  const WheelSetpoints out = Hold(&fb, {1.0, 1.0, 1.0, 1.0}, 0.01, 200, &st);
  for (double v : out.speed_m_s) EXPECT_DOUBLE_EQ(v, 0.01);
  EXPECT_FALSE(st.active);
}

TEST(FeedbackDefault, FrontWorkingHarderSlowsTheFrontPair) {
  // Front torque above rear: the front is commanded too fast for the geometry.
  FeedbackController fb(TestConfig());
  Status st;
  const WheelSetpoints out = Hold(&fb, {1.5, 1.5, 0.5, 0.5}, 0.01, 50, &st);
  EXPECT_LT(out.speed_m_s[0], 0.01);
  EXPECT_LT(out.speed_m_s[1], 0.01);
  EXPECT_DOUBLE_EQ(out.speed_m_s[2], 0.01);
  EXPECT_DOUBLE_EQ(out.speed_m_s[3], 0.01);
  EXPECT_EQ(st.leader, 1);  // rear leads
  EXPECT_TRUE(st.active);
}

TEST(FeedbackDefault, RearPushingSlowsTheRearPair) {
  FeedbackController fb(TestConfig());
  Status st;
  const WheelSetpoints out = Hold(&fb, {0.2, 0.2, 1.8, 1.8}, 0.01, 50, &st);
  EXPECT_DOUBLE_EQ(out.speed_m_s[0], 0.01);
  EXPECT_LT(out.speed_m_s[2], 0.01);
  EXPECT_LT(out.speed_m_s[3], 0.01);
  EXPECT_EQ(st.leader, 0);
}

TEST(FeedbackDefault, DrivingBackwardsTheTorqueInTheDirectionOfTravelDecides) {
  // Backwards, the front pair doing more (negative) work is too fast: slow the front.
  FeedbackController fb(TestConfig());
  Status st;
  const WheelSetpoints out = Hold(&fb, {-0.7, -0.7, -0.5, -0.5}, -0.01, 10, &st);
  EXPECT_GT(out.speed_m_s[0], -0.01);  // smaller magnitude
  EXPECT_LT(out.speed_m_s[0], 0.0);    // same direction
  EXPECT_DOUBLE_EQ(out.speed_m_s[2], -0.01);
}

TEST(FeedbackDefault, NoSpeedExceedsThePlanAndTheFollowerBacksOffAtMostItsBound) {
  Config c = TestConfig();
  FeedbackController fb(c);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> torque(-4.0, 4.0);
  Status st;
  for (int64_t k = 0; k < 5000; ++k) {
    const double v = (k / 1000) % 2 == 0 ? 0.02 : -0.02;
    fb.OnWheelState(State(k, {torque(rng), torque(rng), torque(rng), torque(rng)}, v));
    const WheelSetpoints out = fb.Step(Plan(k, v), &st);
    for (double s : out.speed_m_s) {
      ASSERT_LE(std::abs(s), std::abs(v) + 1e-15);
      // (1 − max_slowdown)·v: a follower may turn back at most 15 % of the lead speed.
      ASSERT_GE(s * v, (1.0 - c.max_slowdown) * v * v - 1e-15);
    }
  }
}

TEST(FeedbackDefault, TheCorrectionIsASpeedDifferenceWhateverTheDriveSpeed) {
  // The drivetrain spring turns a speed mismatch into torque at k/r whatever the drive
  // speed, so the same torque difference asks for the same speed difference at 5 and
  // at 20 mm/s (a ratio law would ask for 4x more at 20 mm/s).
  Status slow_st, fast_st;
  FeedbackController slow(TestConfig()), fast(TestConfig());
  const WheelSetpoints a = Hold(&slow, {0.6, 0.6, 0.4, 0.4}, 0.005, 3, &slow_st);
  const WheelSetpoints b = Hold(&fast, {0.6, 0.6, 0.4, 0.4}, 0.020, 3, &fast_st);
  EXPECT_GT(0.005 - a.speed_m_s[0], 1e-5);
  EXPECT_NEAR(0.005 - a.speed_m_s[0], 0.020 - b.speed_m_s[0], 1e-12);
}

TEST(FeedbackDefault, AFeedforwardRatioPassesUnchangedWhenThePairsDoNotFight) {
  // On top of feedforward the input already holds q_m (rear follows at 0.375): with no
  // fight there is nothing to trim, and the feedforward's leader stays the leader.
  FeedbackController fb(TestConfig());
  Status st;
  WheelSetpoints out;
  for (int64_t k = 0; k < 100; ++k) {
    fb.OnWheelState(State(k, {0.5, 0.5, 0.5, 0.5}));
    WheelSetpoints in = Plan(k, 0.01);
    in.speed_m_s[2] = in.speed_m_s[3] = 0.00375;
    out = fb.Step(in, &st);
  }
  EXPECT_DOUBLE_EQ(out.speed_m_s[0], 0.01);
  EXPECT_DOUBLE_EQ(out.speed_m_s[3], 0.00375);
  EXPECT_EQ(st.leader, 0);
}

TEST(FeedbackDefault, StaleOrNonFiniteWheelStatePassesThePlanThrough) {
  FeedbackController fb(TestConfig());
  Status st;
  fb.OnWheelState(State(0, {2.0, 2.0, 0.0, 0.0}));
  // 25 ms later, no new wheel state: older than the 20 ms timeout.
  const WheelSetpoints late = fb.Step(Plan(13, 0.01), &st);
  EXPECT_EQ(st.reason, "stale");
  for (double v : late.speed_m_s) EXPECT_DOUBLE_EQ(v, 0.01);
  EXPECT_FALSE(fb.OnWheelState(State(14, {NAN, 0.0, 0.0, 0.0})));
}

TEST(FeedbackDefault, RotorAccelerationTorqueIsNotAGeometryError) {
  // The front pair accelerates while the rear does not; the extra front torque is
  // exactly the rotor's J·α, so after compensation there is nothing to correct.
  Config c = TestConfig();
  c.rotor_inertia_wheel_kg_m2 = 0.026;
  FeedbackController fb(c);
  Status st;
  const double accel_m_s2 = 0.05, r = c.wheel_radius_m;
  const double j_alpha = c.rotor_inertia_wheel_kg_m2 * accel_m_s2 / r;
  for (int64_t k = 0; k < 100; ++k) {
    WheelState s = State(k, {1.0 + j_alpha, 1.0 + j_alpha, 1.0, 1.0});
    const double vf = 0.01 + accel_m_s2 * k * kTickUs * 1e-6;
    s.speed_m_s = {vf, vf, 0.01, 0.01};
    fb.OnWheelState(s);
    fb.Step(Plan(k, 0.01), &st);
    if (k > 1) {
      EXPECT_NEAR(st.torque_diff_nm, 0.0, 1e-9) << k;
    }
  }
}

TEST(FeedbackThesis, AppendixC2LawCorrectsTheRearPairProportionally) {
  Config c = TestConfig();
  c.mode = Mode::kThesis;
  FeedbackController fb(c);
  Status st;
  fb.OnWheelState(State(0, {1.0, 1.2, 0.4, 0.3}));
  const WheelSetpoints out = fb.Step(Plan(0, 0.01), &st);
  const double dtorque = (1.0 + 1.2) - (0.4 + 0.3);  // front sum − rear sum
  EXPECT_DOUBLE_EQ(st.torque_diff_nm, dtorque);
  EXPECT_DOUBLE_EQ(out.speed_m_s[2], 0.01 + c.thesis_delta_vel_m_s_per_nm * dtorque);
  EXPECT_DOUBLE_EQ(out.speed_m_s[0], 0.01);
  // Inside the margin: no correction.
  fb.OnWheelState(State(1, {0.5, 0.5, 0.45, 0.45}));
  const WheelSetpoints quiet = fb.Step(Plan(1, 0.01), &st);
  EXPECT_DOUBLE_EQ(quiet.speed_m_s[2], 0.01);
}

// Closed loop against a compliant two-pair drivetrain whose geometry forces
// v_rear = q · v_front: the wind-up between the pairs grows with the speed
// mismatch, and the pair torques differ by k·wind-up. The controller must remove
// the fight whether the rear must turn slower (q < 1) or faster (q > 1).
//
// `forge`: a wheel state (tick 1000) and a set-point (tick 1500) an hour ahead come between
// the real ones; the forged set-point is passed through as stale (counted by the node).
double ResidualFight(double q, bool forge = false) {
  Config c = TestConfig();
  c.filter_hz = 20.0;
  FeedbackController fb(c);
  const double k_nm_per_m = 40.0 / 0.03;  // 40 N m/rad drivetrain at r = 30 mm
  const int64_t hour_us = 3600000000;
  double windup_m = 0.0;
  double fight = 0.0;
  Status st;
  WheelSetpoints out = Plan(0, 0.01);
  for (int64_t k = 0; k < 2500; ++k) {  // 5 s
    // Rear pushes when it is commanded faster than the geometry lets it go.
    windup_m += (out.speed_m_s[3] - q * out.speed_m_s[0]) * kTickUs * 1e-6;
    const double half = 0.5 * k_nm_per_m * windup_m;
    fb.OnWheelState(State(k, {1.0 - half, 1.0 - half, 1.0 + half, 1.0 + half}));
    if (forge && k == 1000) {
      WheelState forged = State(k, {3.0, 3.0, -3.0, -3.0});
      forged.utime += hour_us;
      fb.OnWheelState(forged);
    }
    if (forge && k == 1500) {
      WheelSetpoints forged = Plan(k, -0.05);
      forged.utime += hour_us;
      fb.Step(forged, &st);
      EXPECT_EQ(st.reason, "stale");
    }
    out = fb.Step(Plan(k, 0.01), &st);
    if (k > 2000) fight = std::max(fight, std::abs(half));
  }
  return fight;
}

TEST(FeedbackDefault, ClosedLoopRemovesTheFightWhenTheRearMustTurnSlower) {
  EXPECT_LT(ResidualFight(0.375), TestConfig().margin_nm);
}

TEST(FeedbackDefault, ClosedLoopRemovesTheFightWhenTheRearMustTurnFaster) {
  EXPECT_LT(ResidualFight(2.0), TestConfig().margin_nm);
}

// Not wedged by one forged time: the dt of the filter and of the set-points comes from
// consecutive utimes and resynchronises at the next real message (common/tick_clock.h).
TEST(FeedbackDefault, ClosedLoopRemovesTheFightAfterAForgedFarFutureStateAndSetpoint) {
  EXPECT_LT(ResidualFight(0.375, true), TestConfig().margin_nm);
  EXPECT_LT(ResidualFight(2.0, true), TestConfig().margin_nm);
}

}  // namespace
}  // namespace occ::feedback
