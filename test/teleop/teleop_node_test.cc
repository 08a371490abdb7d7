// Teleop wiring on memq://: a tick-clock mission publishes one command per wheel-state
// tick stamped with the tick's utime, announces obstacles at their mission time, and
// finishes with stops, whatever one forged or restarted tick time; a device that is not a
// gamepad is refused with a message.
#include "teleop/teleop_node.h"

#include <gtest/gtest.h>

#include <vector>

#include "occ/obstacle_t.hpp"
#include "occ/teleop_t.hpp"
#include "occ/wheel_state_t.hpp"

namespace occ::teleop {
namespace {

class MissionNodeTest : public ::testing::Test {
 protected:
  MissionNodeTest()
      : lcm_("memq://"),
        node_(lcm_, ParseMission("segments:\n"
                                 "  - {linear_speed_m_s: 0.02, duration_s: 0.1}\n"
                                 "  - {angular_speed_rad_s: 0.2, duration_s: 0.1}\n"
                                 "obstacles:\n"
                                 "  - {at_s: 0.05, kind: convex, gamma_deg: 270, "
                                 "distance_m: 0.1}\n"
                                 "end_hold_s: 0.05\n",
                                 "m.yaml")) {
    node_.SubscribeTicks();
    Subscribe<teleop_t>(lcm_, channel::kTeleop, 1000,
                        [this](const teleop_t& m) { teleops_.push_back(m); });
    Subscribe<obstacle_t>(lcm_, channel::kObstacle, 1000,
                          [this](const obstacle_t& m) { obstacles_.push_back(m); });
  }
  void Tick(int64_t utime) {
    wheel_state_t w{};
    w.utime = utime;
    lcm_.publish(channel::kWheelState, &w);
    while (lcm_.handleTimeout(0) > 0) {
    }
  }

  lcm::LCM lcm_;
  MissionNode node_;
  std::vector<teleop_t> teleops_;
  std::vector<obstacle_t> obstacles_;
};

TEST_F(MissionNodeTest, MissionFollowsTheTickClockNotTheWallClock) {
  const int64_t t0 = 42000000;
  for (int k = 0; k <= 200 && !node_.done(); ++k) Tick(t0 + k * 2000);
  // 0.25 s of mission at 2 ms ticks, run in far less wall time.
  ASSERT_TRUE(node_.done());
  ASSERT_GE(teleops_.size(), 125u);
  EXPECT_EQ(teleops_[0].utime, t0);
  EXPECT_EQ(teleops_[0].source, "mission:m.yaml");
  EXPECT_DOUBLE_EQ(teleops_[0].linear_speed_m_s, 0.02);
  EXPECT_TRUE(teleops_[0].deadman);
  EXPECT_DOUBLE_EQ(teleops_[49].linear_speed_m_s, 0.02);    // t = 98 ms
  EXPECT_DOUBLE_EQ(teleops_[50].angular_speed_rad_s, 0.2);  // t = 100 ms
  EXPECT_FALSE(teleops_.back().deadman);                    // finished: stop
  EXPECT_EQ(teleops_.back().linear_speed_m_s, 0.0);
  for (size_t i = 1; i < teleops_.size(); ++i) {
    EXPECT_EQ(teleops_[i].utime - teleops_[i - 1].utime, 2000);
    EXPECT_EQ(teleops_[i].seq, teleops_[i - 1].seq + 1);
  }
  ASSERT_EQ(obstacles_.size(), 1u);
  EXPECT_EQ(obstacles_[0].utime, t0 + 50000);
  EXPECT_EQ(obstacles_[0].kind, "convex");
  EXPECT_DOUBLE_EQ(obstacles_[0].gamma_deg, 270.0);
  EXPECT_EQ(obstacles_[0].direction, 1);
}

TEST_F(MissionNodeTest, ForgedFarFutureTickNeitherEndsTheMissionNorStopsIt) {
  const int64_t t0 = 42000000;
  int k = 0;
  for (; k < 25; ++k) Tick(t0 + k * 2000);  // mission time 0 to 48 ms
  Tick(t0 + k * 2000 + 3600000000);         // forged: an hour ahead
  EXPECT_FALSE(node_.done());               // before: the mission was over at once
  EXPECT_EQ(node_.counters().rejected, 1);
  const size_t before = teleops_.size();
  for (; k <= 200 && !node_.done(); ++k) Tick(t0 + k * 2000);
  // The forged tick moved the mission on by 100 ms: 148 ms, 102 ms before its end.
  EXPECT_TRUE(node_.done());
  EXPECT_EQ(teleops_.size(), before + 52);
  for (size_t i = before; i + 1 < teleops_.size(); ++i) {
    EXPECT_EQ(teleops_[i].utime, t0 + static_cast<int64_t>(i - 1) * 2000);
    EXPECT_EQ(teleops_[i].deadman, i + 26 < teleops_.size()) << i;  // the end hold: stops
  }
  EXPECT_EQ(node_.counters().rejected, 1);
}

TEST_F(MissionNodeTest, RestartedTickClockContinuesTheMissionWhereItWas) {
  const int64_t t0 = 42000000;
  for (int k = 0; k <= 20; ++k) Tick(t0 + k * 2000);  // mission time 0 to 40 ms
  for (int k = 0; k <= 40; ++k) Tick(k * 2000);       // a respawned simulator: from 0
  ASSERT_EQ(teleops_.size(), 62u);
  EXPECT_DOUBLE_EQ(teleops_[50].angular_speed_rad_s, 0.0);  // 98 ms
  EXPECT_DOUBLE_EQ(teleops_[51].angular_speed_rad_s, 0.2);  // 100 ms
  EXPECT_EQ(teleops_[51].utime, 30 * 2000);
  EXPECT_EQ(node_.counters().rejected, 0);
}

TEST_F(MissionNodeTest, NothingIsPublishedAfterDone) {
  for (int k = 0; k <= 200; ++k) Tick(k * 2000);
  const size_t n = teleops_.size();
  Tick(1000000);
  EXPECT_EQ(teleops_.size(), n);
}

TEST(GamepadDevice, NonInputDeviceIsRefusedWithAMessage) {
  GamepadMapping mapping;
  GamepadMapper mapper(mapping);
  std::string error;
  EXPECT_EQ(GamepadDevice::Open("/dev/null", mapping, &mapper, &error), nullptr);
  EXPECT_NE(error.find("/dev/null"), std::string::npos) << error;
  EXPECT_EQ(GamepadDevice::Open("/nonexistent/event9", mapping, &mapper, &error), nullptr);
  EXPECT_NE(error.find("No such file"), std::string::npos) << error;
}

TEST(GamepadNode, MissingDeviceSendsStopCommands) {
  lcm::LCM lcm("memq://");
  std::vector<teleop_t> got;
  Subscribe<teleop_t>(lcm, channel::kTeleop, 100, [&](const teleop_t& m) { got.push_back(m); });
  GamepadConfig config;
  config.device = "/nonexistent/event9";
  GamepadNode node(lcm, config);
  node.OnTimer(0);
  node.OnTimer(50000);
  while (lcm.handleTimeout(0) > 0) {
  }
  ASSERT_EQ(got.size(), 2u);
  for (const teleop_t& t : got) {
    EXPECT_FALSE(t.deadman);
    EXPECT_EQ(t.linear_speed_m_s, 0.0);
    EXPECT_EQ(t.source, "gamepad");
  }
  EXPECT_EQ(node.counters().state, "no device");
}

}  // namespace
}  // namespace occ::teleop
