// Drivetrain wiring on memq://: wheel state per motor tick (same seq/utime), motor
// commands per set-point (the set-point's seq/utime), hold commands on stale ticks and while
// a drive is not usable, forged far-future times, and in lockstep ticks that wait for the
// set-point of the tick before.
#include "drivetrain/drivetrain_node.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "occ/motor_cmd_t.hpp"
#include "occ/wheel_state_t.hpp"

namespace occ::drivetrain {
namespace {

class DrivetrainNodeTest : public ::testing::Test {
 protected:
  DrivetrainNodeTest()
      : lcm_("memq://"), node_(lcm_, Config(), ModelFromRobot(RobotConfig{}), channel::kWheelPlan) {
    Subscribe<wheel_state_t>(lcm_, channel::kWheelState, 1000,
                             [this](const wheel_state_t& m) { wheels_.push_back(m); });
    Subscribe<motor_cmd_t>(lcm_, channel::kMotorCmd, 1000,
                           [this](const motor_cmd_t& m) { cmds_.push_back(m); });
  }
  static DrivetrainConfig Config() {
    DrivetrainConfig c;
    c.limits = {0.1, 100.0, 1e6};  // effectively unlimited: check the plumbing
    return c;
  }
  void Pump() {
    while (lcm_.handleTimeout(0) > 0) {
    }
  }
  static int64_t Utime(int64_t seq) { return 1000000 + seq * 2000; }
  void MotorTick(int64_t seq, double motor_velocity = 0.0, int32_t status = 1) {
    motor_state_t m{};
    m.seq = seq;
    m.utime = Utime(seq);
    for (int i = 0; i < 4; ++i) {
      m.velocity_rad_s[i] = motor_velocity * (IsLeft(i) ? 1.0 : -1.0);
      m.status[i] = status;
    }
    Publish(m);
  }
  void Publish(const motor_state_t& m) {
    lcm_.publish(channel::kMotorState, &m);
    Pump();
  }
  void Plan(int64_t seq, double speed, int64_t utime_offset = 0) {
    wheel_speeds_t s{};
    s.seq = seq;
    s.utime = Utime(seq) + utime_offset;
    s.stage = "plan";
    for (double& v : s.speed_m_s) v = speed;
    s.enable = true;
    lcm_.publish(channel::kWheelPlan, &s);
    Pump();
  }

  lcm::LCM lcm_;
  DrivetrainNode node_;
  std::vector<wheel_state_t> wheels_;
  std::vector<motor_cmd_t> cmds_;
};

TEST_F(DrivetrainNodeTest, MotorTickBecomesForwardWheelStateWithTheSameSeqAndUtime) {
  MotorTick(7, 88.0);  // mirrored motors: right ones report -88 rad/s
  ASSERT_EQ(wheels_.size(), 1u);
  EXPECT_EQ(wheels_[0].seq, 7);
  EXPECT_EQ(wheels_[0].utime, Utime(7));
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(wheels_[0].valid[i]);
    EXPECT_NEAR(wheels_[0].speed_m_s[i], 0.01, 1e-12);
  }
}

TEST_F(DrivetrainNodeTest, SetpointBecomesMotorCommandWithTheSetpointsSeq) {
  MotorTick(1);
  Plan(1, 0.0);
  MotorTick(2);
  Plan(2, 0.02);
  ASSERT_EQ(cmds_.size(), 2u);
  EXPECT_EQ(cmds_[1].seq, 2);
  EXPECT_EQ(cmds_[1].utime, Utime(2));
  EXPECT_GT(cmds_[1].velocity_rad_s[kFrontLeft], 0.0);
  EXPECT_LT(cmds_[1].velocity_rad_s[kFrontRight], 0.0);
}

TEST_F(DrivetrainNodeTest, SetpointSourceDyingHoldsWithinTimeoutPlusOneTick) {
  int64_t seq = 1;
  for (; seq <= 50; ++seq) {
    MotorTick(seq);
    Plan(seq, 0.02);
  }
  const size_t before = cmds_.size();
  const int64_t last_plan_utime = Utime(seq - 1);
  for (; seq <= 80; ++seq) MotorTick(seq);
  ASSERT_GT(cmds_.size(), before);
  const motor_cmd_t& hold = cmds_[before];
  EXPECT_FALSE(hold.enable);
  for (double v : hold.velocity_rad_s) EXPECT_EQ(v, 0.0);
  // First hold command: after the 20 ms timeout, within one more 2 ms tick.
  EXPECT_GT(hold.utime - last_plan_utime, 20000);
  EXPECT_LE(hold.utime - last_plan_utime, 20000 + 2000);
  EXPECT_EQ(node_.counters().state, "hold");
  EXPECT_GT(node_.counters().stale, 0);
}

TEST_F(DrivetrainNodeTest, FaultedMotorsAreInvalidAndCounted) {
  MotorTick(1, 10.0, 1 | 2);  // enabled + fault
  ASSERT_EQ(wheels_.size(), 1u);
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(wheels_[0].valid[i]);
  EXPECT_EQ(node_.counters().rejected, 4);
}

TEST_F(DrivetrainNodeTest, SkippedTicksAreCountedAsDropped) {
  MotorTick(1);
  MotorTick(5);
  EXPECT_EQ(node_.counters().dropped, 3);
}

constexpr int64_t kHourUs = 3600000000;

TEST_F(DrivetrainNodeTest, FarFutureSetpointIsRejectedCountedAndTheSetpointsGoOn) {
  int64_t seq = 1;
  for (; seq <= 20; ++seq) {
    MotorTick(seq);
    Plan(seq, 0.02);
  }
  // Forged: an hour ahead. For the next tick, so the join hands it over just before it.
  Plan(seq, -0.05, kHourUs);
  const size_t before = cmds_.size();
  for (; seq <= 60; ++seq) {
    MotorTick(seq);
    Plan(seq, 0.02);
  }
  EXPECT_EQ(node_.counters().rejected, 1);
  ASSERT_EQ(cmds_.size(), before + 40);  // one command per set-point, no hold
  for (size_t i = before; i < cmds_.size(); ++i) {
    EXPECT_TRUE(cmds_[i].enable) << i;
    EXPECT_GT(cmds_[i].velocity_rad_s[kFrontLeft], 0.0) << i;
  }
  EXPECT_EQ(node_.counters().state, "running");
  EXPECT_EQ(node_.counters().stale, 0);
}

TEST_F(DrivetrainNodeTest, FarFutureTickCostsOnlyThatTick) {
  int64_t seq = 1;
  for (; seq <= 20; ++seq) {
    MotorTick(seq);
    Plan(seq, 0.02);
  }
  motor_state_t forged{};
  forged.seq = seq;
  forged.utime = Utime(seq) + kHourUs;
  for (int32_t& s : forged.status) s = 1;
  Publish(forged);
  ASSERT_FALSE(cmds_.empty());
  EXPECT_FALSE(cmds_.back().enable);  // the forged tick: the set-points look an hour old
  const size_t before = cmds_.size();
  for (; seq <= 60; ++seq) {
    MotorTick(seq);
    Plan(seq, 0.02);
  }
  EXPECT_EQ(node_.new_epochs(), 1);
  ASSERT_EQ(cmds_.size(), before + 40);
  for (size_t i = before; i < cmds_.size(); ++i) EXPECT_TRUE(cmds_[i].enable) << i;
  EXPECT_GT(cmds_.back().velocity_rad_s[kFrontLeft], 0.0);
  EXPECT_EQ(node_.counters().state, "running");
}

TEST_F(DrivetrainNodeTest, DriveNotUsableHoldsAllFourAndIsCounted) {
  int64_t seq = 1;
  for (; seq <= 20; ++seq) {
    MotorTick(seq);
    Plan(seq, 0.02);
  }
  const size_t before = cmds_.size();
  motor_state_t lost{};
  for (int64_t end = seq + 10; seq < end; ++seq) {
    lost.seq = seq;
    lost.utime = Utime(seq);
    for (int32_t& s : lost.status) s = 1;
    lost.status[kFrontRight] = 1 | 4;  // heartbeat lost
    Publish(lost);
    Plan(seq, 0.02);
  }
  ASSERT_EQ(cmds_.size(), before + 10);  // one hold command per tick, none per set-point
  for (size_t i = before; i < cmds_.size(); ++i) {
    EXPECT_FALSE(cmds_[i].enable) << i;
    for (double v : cmds_[i].velocity_rad_s) EXPECT_EQ(v, 0.0) << i;
  }
  EXPECT_EQ(node_.counters().state, "hold (drive not usable)");
  EXPECT_EQ(node_.drive_holds(), 1);
  EXPECT_EQ(node_.counters().stale, 0);
  MotorTick(seq);
  Plan(seq, 0.02);
  ASSERT_EQ(cmds_.size(), before + 11);
  EXPECT_TRUE(cmds_.back().enable);
  EXPECT_EQ(node_.counters().state, "running");
}

// Lockstep (setpoint_sync_wait_s > 0) on memq://: what a node publishes, in order.
struct SyncedRig {
  SyncedRig()
      : lcm("memq://"), node(lcm, Config(), ModelFromRobot(RobotConfig{}), channel::kWheelPlan) {
    Subscribe<wheel_state_t>(lcm, channel::kWheelState, 1000, [this](const wheel_state_t& m) {
      out.push_back("state " + std::to_string(m.seq));
    });
    Subscribe<motor_cmd_t>(lcm, channel::kMotorCmd, 1000, [this](const motor_cmd_t& m) {
      out.push_back("cmd " + std::to_string(m.seq) + (m.enable ? " " : " hold ") +
                    std::to_string(m.velocity_rad_s[kFrontLeft]));
    });
  }
  static DrivetrainConfig Config() {
    DrivetrainConfig c;
    c.setpoint_sync_wait_s = 1.0;
    return c;
  }
  void Pump() {
    while (lcm.handleTimeout(0) > 0) {
    }
  }
  static int64_t Utime(int64_t seq) { return 1000000 + seq * 2000; }
  void MotorTick(int64_t seq) {
    motor_state_t m{};
    m.seq = seq;
    m.utime = Utime(seq);
    for (int32_t& s : m.status) s = 1;
    lcm.publish(channel::kMotorState, &m);
    Pump();
  }
  void Plan(int64_t seq) {
    wheel_speeds_t s{};
    s.seq = seq;
    s.utime = Utime(seq);
    s.stage = "plan";
    for (double& v : s.speed_m_s) v = 0.02;
    s.enable = true;
    lcm.publish(channel::kWheelPlan, &s);
    Pump();
  }

  lcm::LCM lcm;
  DrivetrainNode node;
  std::vector<std::string> out;
};

TEST(SyncedDrivetrainNode, TicksAheadOfTheirSetpointsAreHandledInLockstepOrder) {
  SyncedRig lockstep;
  for (int64_t seq = 1; seq <= 30; ++seq) {
    lockstep.MotorTick(seq);
    lockstep.Plan(seq);
  }
  // A replay's player after a stall: 30 ticks (60 ms) before the set-points of any. Handled
  // on arrival, tick 12 would find the newest set-point 22 ms old and hold.
  SyncedRig burst;
  for (int64_t seq = 1; seq <= 30; ++seq) burst.MotorTick(seq);
  EXPECT_EQ(burst.node.waiting(), 29u);
  for (int64_t seq = 1; seq <= 30; ++seq) burst.Plan(seq);
  EXPECT_EQ(burst.node.waiting(), 0u);
  EXPECT_EQ(burst.out, lockstep.out);
  EXPECT_EQ(burst.node.counters().stale, 0);
  EXPECT_EQ(burst.node.counters().state, "running");
}

TEST(SyncedDrivetrainNode, ExpiredWaitHandlesTheTicksAndStopsWaitingUntilSetpointsCatchUp) {
  SyncedRig rig;
  rig.MotorTick(1);
  rig.Plan(1);
  rig.MotorTick(2);
  rig.MotorTick(3);  // waits for the set-point of tick 2
  ASSERT_EQ(rig.node.waiting(), 1u);
  rig.node.OnWall(rig.node.deadline_us() - 1);
  EXPECT_EQ(rig.node.waiting(), 1u);
  rig.node.OnWall(rig.node.deadline_us());
  rig.Pump();
  EXPECT_EQ(rig.node.waiting(), 0u);
  EXPECT_EQ(rig.node.counters().dropped, 1);
  EXPECT_EQ(rig.node.counters().last_seq, 3);
  // A dead set-point source: the ticks go on at once and the hold comes in tick time.
  for (int64_t seq = 4; seq <= 20; ++seq) rig.MotorTick(seq);
  EXPECT_EQ(rig.node.waiting(), 0u);
  EXPECT_EQ(rig.node.counters().state, "hold");
  // The set-points catch up with the newest tick: ticks wait for them again.
  rig.Plan(20);
  rig.MotorTick(21);
  rig.MotorTick(22);
  EXPECT_EQ(rig.node.waiting(), 1u);
}

}  // namespace
}  // namespace occ::drivetrain
