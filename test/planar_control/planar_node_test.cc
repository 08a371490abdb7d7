// Planar control wiring on memq://: a plan per wheel-state tick with the tick's seq/utime,
// the latest teleop command, staleness measured in tick time, rejected commands counted.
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
  void Teleop(double v, double omega, bool deadman, int64_t utime) {
    teleop_t t{};
    t.utime = utime;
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
  Tick(2, 2000);
  EXPECT_EQ(plans_.size(), 1u);
  EXPECT_EQ(node_.counters().rejected, 1);
}

TEST_F(PlanarNodeTest, TickLockedTeleopIsWaitedForAndItsCommandUsedOnItsOwnTick) {
  Tick(1, 2000);
  Teleop(0.02, 0.0, true, 2000);  // stamped with the tick: a tick-clock mission
  Tick(2, 4000);
  EXPECT_TRUE(node_.waiting());
  EXPECT_EQ(plans_.size(), 1u);  // tick 2 waits for its command
  Teleop(-0.02, 0.0, true, 4000);
  EXPECT_FALSE(node_.waiting());
  ASSERT_EQ(plans_.size(), 2u);
  EXPECT_EQ(plans_[1].seq, 2);
  // Tick 1 had no command yet (0); tick 2 uses tick 2's command, one ramp step of
  // 10 m/s^2 * 2 ms towards -0.02 m/s.
  EXPECT_DOUBLE_EQ(plans_[1].speed_m_s[kFrontLeft], -0.02);
}

TEST_F(PlanarNodeTest, TeleopOneTickBehindLocksAndIsWaitedFor) {
  Tick(1, 2000);
  Tick(2, 4000);
  Teleop(0.02, 0.0, true, 2000);  // answers tick 1 after tick 2 was planned
  Tick(3, 6000);
  EXPECT_TRUE(node_.waiting());
  Teleop(0.02, 0.0, true, 6000);
  EXPECT_FALSE(node_.waiting());
  EXPECT_EQ(plans_.size(), 3u);
}

TEST_F(PlanarNodeTest, ExpiredWaitPlansWithNewestCommandAndStopsWaiting) {
  Tick(1, 2000);
  Teleop(0.02, 0.0, true, 2000);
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

TEST_F(PlanarNodeTest, WallClockStampedTeleopIsNeverWaitedFor) {
  Tick(1, 2000);
  Teleop(0.02, 0.0, true, 1765500000000000);  // gamepad: wall clock
  Tick(2, 4000);
  EXPECT_FALSE(node_.waiting());
  EXPECT_EQ(plans_.size(), 2u);
}

}  // namespace
}  // namespace occ::planar
