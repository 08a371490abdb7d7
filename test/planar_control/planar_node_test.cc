// Planar control wiring on memq://: a plan per wheel-state tick with the tick's seq/utime,
// the latest teleop command, staleness measured in tick time, rejected commands counted,
// commands that answer a tick (teleop_t.tick_seq) used on that tick whichever of the two
// arrives first, commands tied to no tick taken on arrival.
#include "planar_control/planar_node.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "occ/wheel_speeds_t.hpp"

namespace occ::planar {
namespace {

class PlanarNodeTest : public ::testing::Test {
 protected:
  PlanarNodeTest() : lcm_("memq://"), node_(lcm_, Config()) {
    Subscribe<wheel_speeds_t>(lcm_, channel::kWheelPlan, 100,
                              [this](const wheel_speeds_t& m) { plans_.push_back(m); });
  }
  static PlanarConfig Config() {
    PlanarConfig c;
    c.linear_accel_m_s2 = 10.0;  // reach the command within one tick
    return c;
  }
  void Pump() {
    while (lcm_.handleTimeout(0) > 0) {
    }
  }
  void Tick(int64_t seq, int64_t utime) {
    wheel_state_t w{};
    w.seq = seq;
    w.utime = utime;
    lcm_.publish(channel::kWheelState, &w);
    Pump();
  }
  // `tick_seq`: the tick the command answers (-1: none, a wall-clock source).
  void Teleop(double v, double omega, bool deadman, int64_t utime, int64_t tick_seq = -1) {
    teleop_t t{};
    t.utime = utime;
    t.tick_seq = tick_seq;
    t.source = "test";
    t.linear_speed_m_s = v;
    t.angular_speed_rad_s = omega;
    t.deadman = deadman;
    lcm_.publish(channel::kTeleop, &t);
    Pump();
  }

  lcm::LCM lcm_;
  PlanarNode node_;
  std::vector<wheel_speeds_t> plans_;
};

TEST_F(PlanarNodeTest, PublishesOnePlanPerTickCarryingSeqAndUtime) {
  Teleop(0.02, 0.0, true, 0);
  for (int64_t s = 1; s <= 5; ++s) Tick(s, 7000000 + s * 2000);
  ASSERT_EQ(plans_.size(), 5u);
  for (size_t i = 0; i < plans_.size(); ++i) {
    EXPECT_EQ(plans_[i].seq, static_cast<int64_t>(i + 1));
    EXPECT_EQ(plans_[i].utime, 7000000 + static_cast<int64_t>(i + 1) * 2000);
    EXPECT_EQ(plans_[i].stage, "plan");
  }
  EXPECT_DOUBLE_EQ(plans_.back().speed_m_s[kRearLeft], 0.02);
  EXPECT_TRUE(plans_.back().enable);
  EXPECT_TRUE(node_.counters().ready);
  EXPECT_EQ(node_.counters().last_seq, 5);
}

TEST_F(PlanarNodeTest, TeleopStalenessFollowsTickTimeNotTeleopUtime) {
  // The teleop stamps wall time far from the tick clock: irrelevant, arrival counts.
  Tick(1, 1000);
  Teleop(0.02, 0.0, true, 999999999999);
  int64_t seq = 2;
  // The stop ramp from 0.02 m/s takes 0.1 s: at speed until 0.4 s after arrival.
  for (; seq <= 201; ++seq) Tick(seq, 1000 + (seq - 1) * 2000);
  EXPECT_DOUBLE_EQ(plans_.back().speed_m_s[kFrontLeft], 0.02);
  EXPECT_EQ(node_.counters().stale, 0);
  for (; seq <= 251; ++seq) Tick(seq, 1000 + (seq - 1) * 2000);  // 0.5 s: zero, not stale
  EXPECT_EQ(plans_.back().speed_m_s[kFrontLeft], 0.0);
  EXPECT_EQ(node_.counters().stale, 0);
  EXPECT_EQ(node_.counters().state, "teleop going stale");
  for (; seq <= 400; ++seq) Tick(seq, 1000 + (seq - 1) * 2000);  // 0.8 s after arrival
  EXPECT_GT(node_.counters().stale, 0);
  EXPECT_EQ(plans_.back().speed_m_s[kFrontLeft], 0.0);
  EXPECT_FALSE(plans_.back().enable);
}

TEST_F(PlanarNodeTest, NonFiniteTeleopIsRejectedAndCounted) {
  Teleop(0.02, 0.0, true, 0);
  Teleop(std::nan(""), 0.0, true, 0);
  Teleop(5.0, 0.0, true, 0);
  Tick(1, 2000);
  Tick(2, 4000);
  EXPECT_EQ(node_.counters().rejected, 2);
  EXPECT_DOUBLE_EQ(plans_.back().speed_m_s[kFrontRight], 0.02);
}

TEST_F(PlanarNodeTest, OutOfOrderTickIsRejectedWithoutAPlan) {
  Tick(1, 4000);
  Tick(2, 2000);  // a newer seq from an older time
  EXPECT_EQ(plans_.size(), 1u);
  EXPECT_EQ(node_.counters().rejected, 1);
}

TEST_F(PlanarNodeTest, RestartedTickSourceIsPlannedFromItsFirstTick) {
  Teleop(0.02, 0.0, true, 0);
  for (int64_t s = 1; s <= 5; ++s) Tick(s, 1000000 + s * 2000);
  // The simulator restarts: seq and utime count from the start again.
  for (int64_t s = 0; s <= 3; ++s) Tick(s, s * 2000);
  ASSERT_EQ(plans_.size(), 9u);
  EXPECT_EQ(plans_.back().seq, 3);
  EXPECT_EQ(plans_.back().utime, 6000);
  EXPECT_EQ(node_.counters().rejected, 0);
}

TEST_F(PlanarNodeTest, FarFutureTickCostsOnlyThatTickAndThePlansGoOn) {
  const int64_t kHourUs = 3600000000;
  int64_t seq = 1;
  for (; seq <= 5; ++seq) {
    Teleop(0.02, 0.0, true, 0);  // a gamepad: one command per period, tied to no tick
    Tick(seq, seq * 2000);
  }
  Tick(seq, seq * 2000 + kHourUs);  // forged: an hour ahead, with the next seq
  for (++seq; seq <= 20; ++seq) {
    Teleop(0.02, 0.0, true, 0);
    Tick(seq, seq * 2000);
  }
  // Every real tick is planned (before: refused as older than the forged one, for an hour).
  ASSERT_EQ(plans_.size(), 20u);
  EXPECT_EQ(node_.counters().rejected, 0);
  EXPECT_EQ(node_.new_epochs(), 1);
  for (size_t i = 6; i < plans_.size(); ++i) {
    EXPECT_EQ(plans_[i].seq, static_cast<int64_t>(i + 1));
    EXPECT_EQ(plans_[i].utime, static_cast<int64_t>(i + 1) * 2000);
    EXPECT_TRUE(plans_[i].enable);
  }
  // The command stamped on the forged tick's clock is dropped with it: from the next one on
  // the plans follow the commands again.
  for (size_t i = 7; i < plans_.size(); ++i) {
    EXPECT_DOUBLE_EQ(plans_[i].speed_m_s[kFrontLeft], 0.02) << i;
  }
  EXPECT_EQ(node_.counters().state, "running");
}

TEST_F(PlanarNodeTest, CommandTimedBeforeTheTickClockWentBackStillGoesStale) {
  Tick(1, 10000000);
  Teleop(0.02, 0.0, true, 0);  // stamped 10 s; then the teleop dies
  // A restarted simulator: seq and utime from 0. The command is dropped, not live until the
  // new clock passes 10.5 s.
  for (int64_t s = 0; s <= 10; ++s) Tick(s, s * 2000);
  EXPECT_EQ(plans_.back().speed_m_s[kFrontLeft], 0.0);
  EXPECT_EQ(node_.counters().state, "no command");
}

TEST_F(PlanarNodeTest, TickLockedTeleopIsWaitedForAndItsCommandUsedOnItsOwnTick) {
  Tick(1, 2000);
  Teleop(0.02, 0.0, true, 2000, 1);  // answers tick 1: a tick-clock mission
  Tick(2, 4000);
  EXPECT_TRUE(node_.waiting());
  EXPECT_EQ(plans_.size(), 1u);  // tick 2 waits for its command
  Teleop(-0.02, 0.0, true, 4000, 2);
  EXPECT_FALSE(node_.waiting());
  ASSERT_EQ(plans_.size(), 2u);
  EXPECT_EQ(plans_[1].seq, 2);
  // Tick 1 had no command yet (0); tick 2 uses tick 2's command, one ramp step of
  // 10 m/s^2 * 2 ms towards -0.02 m/s.
  EXPECT_DOUBLE_EQ(plans_[1].speed_m_s[kFrontLeft], -0.02);
}

TEST_F(PlanarNodeTest, TeleopIsWaitedForOnceItHasCaughtUpWithTheTicks) {
  Tick(1, 2000);
  Tick(2, 4000);
  Teleop(0.02, 0.0, true, 2000, 1);  // answers tick 1 after tick 2 was planned: behind
  Tick(3, 6000);
  EXPECT_FALSE(node_.waiting());
  EXPECT_EQ(plans_.size(), 3u);
  Teleop(0.02, 0.0, true, 6000, 3);  // answers the newest tick: caught up
  Tick(4, 8000);
  EXPECT_TRUE(node_.waiting());
  Teleop(0.02, 0.0, true, 8000, 4);
  EXPECT_FALSE(node_.waiting());
  EXPECT_EQ(plans_.size(), 4u);
}

TEST_F(PlanarNodeTest, ExpiredWaitPlansWithNewestCommandAndStopsWaiting) {
  Tick(1, 2000);
  Teleop(0.02, 0.0, true, 2000, 1);
  Tick(2, 4000);
  ASSERT_TRUE(node_.waiting());
  node_.OnWall(node_.deadline_us() - 1);
  EXPECT_TRUE(node_.waiting());
  node_.OnWall(node_.deadline_us());
  Pump();
  EXPECT_FALSE(node_.waiting());
  ASSERT_EQ(plans_.size(), 2u);
  EXPECT_DOUBLE_EQ(plans_[1].speed_m_s[kFrontLeft], 0.02);
  EXPECT_EQ(node_.counters().dropped, 1);
  Tick(3, 6000);  // the teleop is no longer waited for
  EXPECT_EQ(plans_.size(), 3u);
}

TEST_F(PlanarNodeTest, SecondTeleopSourceIsRefusedAndCountedWhileTheFirstIsLive) {
  Teleop(0.02, 0.0, true, 0);  // source "test"
  Tick(1, 2000);
  teleop_t t{};
  t.tick_seq = -1;
  t.source = "intruder";
  t.linear_speed_m_s = -0.02;
  t.deadman = true;
  lcm_.publish(channel::kTeleop, &t);
  Pump();
  Tick(2, 4000);
  EXPECT_EQ(node_.counters().rejected, 1);
  EXPECT_DOUBLE_EQ(plans_.back().speed_m_s[kFrontLeft], 0.02);
}

TEST_F(PlanarNodeTest, WallClockStampedTeleopIsNeverWaitedFor) {
  Tick(1, 2000);
  Teleop(0.02, 0.0, true, 1765500000000000);  // gamepad: wall clock
  Tick(2, 4000);
  EXPECT_FALSE(node_.waiting());
  EXPECT_EQ(plans_.size(), 2u);
}

// A lockstep graph's planar control (teleop_sync_from_start) on memq://, fed a tick-clock
// mission: the plans it publishes.
struct LockstepRig {
  LockstepRig() : lcm("memq://"), node(lcm, Config()) {
    Subscribe<wheel_speeds_t>(lcm, channel::kWheelPlan, 1000,
                              [this](const wheel_speeds_t& m) { plans.push_back(m); });
  }
  static PlanarConfig Config() {
    PlanarConfig c;
    c.teleop_sync_from_start = true;
    c.teleop_sync_wait_s = 1.0;
    c.linear_accel_m_s2 = 10.0;  // at the commanded speed after one tick
    return c;
  }
  void Pump() {
    while (lcm.handleTimeout(0) > 0) {
    }
  }
  static int64_t Utime(int64_t seq) { return seq * 2000; }
  void Tick(int64_t seq) {
    wheel_state_t w{};
    w.seq = seq;
    w.utime = Utime(seq);
    lcm.publish(channel::kWheelState, &w);
    Pump();
  }
  // The mission: 0.1 m/s, whose stop ramp takes the whole 0.5 s stale timeout (a command
  // 2 ms old would start it), turning from tick 50, deadman released after tick 100.
  void Command(int64_t seq) {
    teleop_t t{};
    t.utime = Utime(seq);
    t.tick_seq = seq;
    t.source = "mission";
    t.linear_speed_m_s = 0.1;
    t.angular_speed_rad_s = seq >= 50 ? 0.2 : 0.0;
    t.deadman = seq <= 100;
    lcm.publish(channel::kTeleop, &t);
    Pump();
  }

  lcm::LCM lcm;
  PlanarNode node;
  std::vector<wheel_speeds_t> plans;
};

TEST(LockstepPlanarNode, CommandsBeforeTheirTicksGiveThePlansOfCommandsAfterThem) {
  // The teleop's command after its tick (lockstep), and three ticks ahead of it (a replay:
  // the player's commands overtake the ticks that pass through the drivetrain).
  LockstepRig after, before;
  for (int64_t seq = 0; seq < 3; ++seq) before.Command(seq);
  for (int64_t seq = 0; seq <= 500; ++seq) {
    after.Tick(seq);
    after.Command(seq);
    before.Command(seq + 3);
    before.Tick(seq);
  }
  ASSERT_EQ(after.plans.size(), 501u);
  ASSERT_EQ(before.plans.size(), after.plans.size());
  for (size_t i = 0; i < after.plans.size(); ++i) {
    EXPECT_EQ(before.plans[i].seq, after.plans[i].seq);
    EXPECT_EQ(before.plans[i].enable, after.plans[i].enable) << "tick " << i;
    for (int w = 0; w < kNumWheels; ++w) {
      EXPECT_EQ(before.plans[i].speed_m_s[w], after.plans[i].speed_m_s[w]) << "tick " << i;
    }
  }
  EXPECT_GT(after.plans[100].speed_m_s[kFrontLeft], 0.0);
  EXPECT_EQ(after.plans[400].speed_m_s[kFrontLeft], 0.0);
  EXPECT_EQ(before.node.counters().dropped, 0);
  EXPECT_FALSE(before.node.waiting());
}

TEST(LockstepPlanarNode, CommandTiedToNoTickIsTakenOnArrivalAndNeverWaitedFor) {
  LockstepRig rig;
  rig.Tick(0);
  rig.Command(0);
  teleop_t t{};
  t.utime = 1765500000000000;  // the mission, now on the wall clock
  t.tick_seq = -1;
  t.source = "mission";  // the same source: another would be refused (one at a time)
  t.linear_speed_m_s = -0.02;
  t.deadman = true;
  rig.lcm.publish(channel::kTeleop, &t);
  rig.Pump();
  rig.Tick(1);  // no longer waited for: planned at once, with the untied command
  EXPECT_FALSE(rig.node.waiting());
  ASSERT_EQ(rig.plans.size(), 2u);
  EXPECT_LT(rig.plans[1].speed_m_s[kFrontLeft], 0.0);
}

}  // namespace
}  // namespace occ::planar
