// The operator's actions: gamepad buttons and keyboard keys -> obstacle_t announcements,
// cancels and estop_t messages; on memq://, the keyboard node publishes them.
#include "teleop/operator_actions.h"

#include <gtest/gtest.h>
#include <linux/input.h>

#include <vector>

#include "common/config.h"
#include "common/node.h"
#include "occ/teleop_t.hpp"
#include "teleop/gamepad_mapper.h"
#include "teleop/keyboard_mapper.h"
#include "teleop/teleop_config.h"
#include "teleop/teleop_node.h"

namespace occ::teleop {
namespace {

TEST(OperatorActions, AnnouncementsAreTheOperatorsWithTheConfiguredDistance) {
  OperatorActions actions("gamepad", AnnounceConfig{0.07, 0.012});
  const ActionMessages a = actions.On(Action::kConcave90, 1000, 0.02);
  ASSERT_TRUE(a.obstacle);
  EXPECT_FALSE(a.estop);
  EXPECT_EQ(a.obstacle->source, "operator");
  EXPECT_EQ(a.obstacle->kind, "concave");
  EXPECT_EQ(a.obstacle->gamma_deg, 90.0);
  EXPECT_EQ(a.obstacle->distance_m, 0.07);
  EXPECT_EQ(a.obstacle->tick_seq, -1);
  EXPECT_EQ(a.obstacle->direction, 1);
  EXPECT_FALSE(a.obstacle->revises);
  EXPECT_EQ(actions.On(Action::kConcave135, 2000, 0.02).obstacle->gamma_deg, 135.0);
  const ActionMessages convex = actions.On(Action::kConvex270, 3000, -0.02);
  EXPECT_EQ(convex.obstacle->kind, "convex");
  EXPECT_EQ(convex.obstacle->gamma_deg, 270.0);
  EXPECT_EQ(convex.obstacle->direction, -1) << "driving backwards";
  const ActionMessages i = actions.On(Action::kIProfile, 4000, 0.02);
  EXPECT_EQ(i.obstacle->kind, "iprofile");
  EXPECT_EQ(i.obstacle->size_m, 0.012);
}

TEST(OperatorActions, CancelRevisesTheLastAnnouncementOnce) {
  OperatorActions actions("keyboard", AnnounceConfig{});
  EXPECT_FALSE(actions.On(Action::kCancel, 500, 0.0).obstacle) << "nothing to cancel";
  const int64_t seq = actions.On(Action::kConcave90, 1000, 0.02).obstacle->seq;
  const ActionMessages c = actions.On(Action::kCancel, 1000, 0.02);  // same microsecond
  ASSERT_TRUE(c.obstacle);
  EXPECT_EQ(c.obstacle->kind, "cancel");
  EXPECT_TRUE(c.obstacle->revises);
  EXPECT_EQ(c.obstacle->revises_seq, seq);
  EXPECT_GT(c.obstacle->seq, seq) << "seqs stay distinct within one microsecond";
  EXPECT_FALSE(actions.On(Action::kCancel, 3000, 0.02).obstacle) << "cancelled already";
}

TEST(OperatorActions, EstopAndReleaseCarryTheirSource) {
  OperatorActions actions("gamepad", AnnounceConfig{});
  const ActionMessages e = actions.On(Action::kEstop, 1000, 0.02);
  ASSERT_TRUE(e.estop);
  EXPECT_FALSE(e.obstacle);
  EXPECT_TRUE(e.estop->engaged);
  EXPECT_EQ(e.estop->source, "gamepad");
  EXPECT_TRUE(actions.estop_sent());
  const ActionMessages r = actions.On(Action::kRelease, 2000, 0.0);
  EXPECT_FALSE(r.estop->engaged);
  EXPECT_EQ(r.estop->source, "gamepad");
  EXPECT_FALSE(actions.estop_sent());
}

GamepadMapper PadWithButtons() {
  GamepadMapping m;
  m.linear = {ABS_Y, -0.04, 0.1};
  m.angular = {ABS_X, -0.5, 0.1};
  m.deadman_button = BTN_TL;
  m.buttons = {{BTN_SOUTH, Action::kConcave90}, {BTN_START, Action::kEstop}};
  GamepadMapper p(m);
  p.SetAxisRange(ABS_X, -32768, 32767);
  p.SetAxisRange(ABS_Y, -32768, 32767);
  return p;
}

TEST(GamepadActions, APressIsOneActionAtTheEndOfItsFrame) {
  GamepadMapper p = PadWithButtons();
  p.OnEvent(EV_KEY, BTN_SOUTH, 1);
  EXPECT_TRUE(p.TakeActions().empty()) << "before SYN_REPORT";
  p.OnEvent(EV_SYN, SYN_REPORT, 0);
  EXPECT_EQ(p.TakeActions(), std::vector<Action>{Action::kConcave90});
  EXPECT_TRUE(p.TakeActions().empty()) << "taken once";
  p.OnEvent(EV_KEY, BTN_SOUTH, 2);  // autorepeat
  p.OnEvent(EV_SYN, SYN_REPORT, 0);
  p.OnEvent(EV_KEY, BTN_SOUTH, 0);  // release
  p.OnEvent(EV_SYN, SYN_REPORT, 0);
  EXPECT_TRUE(p.TakeActions().empty());
}

// libevdev's state replay after SYN_DROPPED reports held buttons as presses: only an
// e-stop passes until the deadman is pressed again.
TEST(GamepadActions, AfterDroppedEventsOnlyTheEstopPasses) {
  GamepadMapper p = PadWithButtons();
  p.OnEvent(EV_SYN, SYN_DROPPED, 0);
  p.OnEvent(EV_KEY, BTN_SOUTH, 1);
  p.OnEvent(EV_KEY, BTN_START, 1);
  p.OnEvent(EV_SYN, SYN_REPORT, 0);
  EXPECT_EQ(p.TakeActions(), std::vector<Action>{Action::kEstop});
  p.OnEvent(EV_KEY, BTN_TL, 1);  // a fresh deadman press
  p.OnEvent(EV_KEY, BTN_SOUTH, 1);
  p.OnEvent(EV_SYN, SYN_REPORT, 0);
  EXPECT_EQ(p.TakeActions(), std::vector<Action>{Action::kConcave90});
}

TEST(TeleopConfig, ShippedButtonsAndAnnounceDistance) {
  const TeleopConfig c = LoadTeleopConfig("config/teleop.yaml");
  EXPECT_EQ(c.gamepad.mapping.buttons.at(BTN_START), Action::kEstop);
  EXPECT_EQ(c.gamepad.mapping.buttons.at(BTN_SELECT), Action::kRelease);
  EXPECT_EQ(c.gamepad.mapping.buttons.at(BTN_SOUTH), Action::kConcave90);
  EXPECT_EQ(c.announce.distance_m, 0.05);
}

std::string ConfigWithButtons(const std::string& buttons) {
  return "publish_rate_hz: 20\n"
         "gamepad:\n"
         "  linear: {axis: ABS_Y, scale_m_s: -0.04}\n"
         "  angular: {axis: ABS_X, scale_rad_s: -0.5}\n"
         "  deadman_button: BTN_TL\n"
         "  buttons: {" +
         buttons +
         "}\n"
         "keyboard: {linear_step_m_s: 0.005, angular_step_rad_s: 0.05, "
         "max_linear_speed_m_s: 0.05, max_angular_speed_rad_s: 0.5}\n";
}

TEST(TeleopConfig, BadButtonsAreRejectedNamingTheKey) {
  auto error = [](const std::string& buttons) {
    try {
      ParseTeleopConfig(ConfigWithButtons(buttons), "t.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(error("BTN_SOUTH: stop_now").find("gamepad.buttons.BTN_SOUTH"), std::string::npos);
  EXPECT_NE(error("BTN_SOUTH: stop_now").find("estop_release"), std::string::npos);
  EXPECT_NE(error("BTN_BOGUS: estop").find("BTN_BOGUS"), std::string::npos);
  EXPECT_NE(error("BTN_TL: estop").find("deadman"), std::string::npos);
  EXPECT_EQ(error("BTN_MODE: estop"), "accepted");
}

TEST(KeyboardActions, KeysMapToActions) {
  EXPECT_EQ(KeyAction('1'), Action::kConcave90);
  EXPECT_EQ(KeyAction('2'), Action::kConcave135);
  EXPECT_EQ(KeyAction('3'), Action::kConvex270);
  EXPECT_EQ(KeyAction('4'), Action::kIProfile);
  EXPECT_EQ(KeyAction('c'), Action::kCancel);
  EXPECT_EQ(KeyAction('e'), Action::kEstop);
  EXPECT_EQ(KeyAction('R'), Action::kRelease);
  EXPECT_FALSE(KeyAction('r')) << "release needs shift: not by a slip";
  EXPECT_FALSE(KeyAction('w'));
}

// The keyboard node on memq://: 'e' sends the keyboard's e-stop and a disarmed stop, '1'
// an announcement, 'R' the release.
TEST(KeyboardActions, KeyboardNodePublishesEstopAndAnnouncements) {
  lcm::LCM lcm("memq://");
  std::vector<estop_t> estops;
  std::vector<obstacle_t> obstacles;
  std::vector<teleop_t> teleops;
  Subscribe<estop_t>(lcm, channel::kEstop, 100, [&](const estop_t& m) { estops.push_back(m); });
  Subscribe<obstacle_t>(lcm, channel::kObstacle, 100,
                        [&](const obstacle_t& m) { obstacles.push_back(m); });
  Subscribe<teleop_t>(lcm, channel::kTeleop, 100, [&](const teleop_t& m) { teleops.push_back(m); });
  KeyboardNode node(lcm, KeyboardConfig{}, AnnounceConfig{});
  auto drain = [&] {
    while (lcm.handleTimeout(0) > 0) {
    }
  };
  node.OnBytes("ww1");
  drain();
  ASSERT_EQ(obstacles.size(), 1u);
  EXPECT_EQ(obstacles[0].kind, "concave");
  ASSERT_FALSE(teleops.empty());
  EXPECT_TRUE(teleops.back().deadman);
  node.OnBytes("e");
  drain();
  ASSERT_EQ(estops.size(), 1u);
  EXPECT_TRUE(estops[0].engaged);
  EXPECT_EQ(estops[0].source, "keyboard");
  EXPECT_FALSE(teleops.back().deadman) << "the e-stop key also stops and disarms";
  EXPECT_EQ(teleops.back().linear_speed_m_s, 0.0);
  EXPECT_EQ(node.counters().state, "E-STOP sent");
  node.OnBytes("R");
  drain();
  ASSERT_EQ(estops.size(), 2u);
  EXPECT_FALSE(estops[1].engaged);
  EXPECT_EQ(estops[1].source, "keyboard");
}

}  // namespace
}  // namespace occ::teleop
