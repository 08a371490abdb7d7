// Keyboard teleop: key steps, arming, stop and quit, arrow-key decoding.
#include <gtest/gtest.h>
#include <linux/input.h>

#include "common/config.h"
#include "teleop/keyboard_mapper.h"
#include "teleop/teleop_config.h"

namespace occ::teleop {
namespace {

TEST(KeyboardMapper, StartsDisarmedAndMotionKeysArmAndStep) {
  KeyboardMapper k(KeyboardConfig{});
  EXPECT_FALSE(k.command().deadman);
  EXPECT_EQ(k.OnKey('w'), KeyResult::kChanged);
  EXPECT_TRUE(k.command().deadman);
  EXPECT_DOUBLE_EQ(k.command().linear_speed_m_s, 0.005);
  k.OnKey('a');
  EXPECT_DOUBLE_EQ(k.command().angular_speed_rad_s, 0.05);
  k.OnKey('d');
  k.OnKey('d');
  EXPECT_DOUBLE_EQ(k.command().angular_speed_rad_s, -0.05);
}

TEST(KeyboardMapper, RepeatedStepsReturnExactlyToZeroAndSaturate) {
  KeyboardMapper k(KeyboardConfig{});
  for (int i = 0; i < 7; ++i) k.OnKey('w');
  for (int i = 0; i < 7; ++i) k.OnKey('s');
  EXPECT_EQ(k.command().linear_speed_m_s, 0.0);
  for (int i = 0; i < 100; ++i) k.OnKey('s');
  EXPECT_DOUBLE_EQ(k.command().linear_speed_m_s, -0.05);
}

TEST(KeyboardMapper, SpaceStopsAndDisarmsQuitStops) {
  KeyboardMapper k(KeyboardConfig{});
  k.OnKey('w');
  k.OnKey(' ');
  EXPECT_FALSE(k.command().deadman);
  EXPECT_EQ(k.command().linear_speed_m_s, 0.0);
  k.OnKey('w');
  EXPECT_EQ(k.OnKey('q'), KeyResult::kQuit);
  EXPECT_FALSE(k.command().deadman);
  EXPECT_EQ(k.OnKey('z'), KeyResult::kIgnored);
}

TEST(TranslateKeys, ArrowSequencesBecomeLettersAndLoneEscapeStays) {
  EXPECT_EQ(TranslateKeys("\x1b[A\x1b[B\x1b[C\x1b[D"), "wsda");
  EXPECT_EQ(TranslateKeys("w\x1b"), std::string("w\x1b"));
  EXPECT_EQ(TranslateKeys("\x1b[5~x"), "~x");  // unknown sequence: tail passes, harmless
}

TEST(TeleopConfig, ShippedConfigResolvesEvdevNames) {
  const TeleopConfig c = LoadTeleopConfig("config/teleop.yaml");
  EXPECT_EQ(c.gamepad.mapping.linear.code, ABS_Y);
  EXPECT_EQ(c.gamepad.mapping.angular.code, ABS_X);
  EXPECT_EQ(c.gamepad.mapping.deadman_button, BTN_TL);
  EXPECT_LT(c.gamepad.mapping.linear.scale, 0.0);
}

TEST(TeleopConfig, UnknownAxisNameIsRejectedNamingTheKey) {
  const std::string yaml =
      "publish_rate_hz: 20\n"
      "gamepad:\n"
      "  linear: {axis: ABS_WHEELY, scale_m_s: 0.04}\n"
      "  angular: {axis: ABS_X, scale_rad_s: 0.5}\n"
      "  deadman_button: BTN_TL\n"
      "keyboard: {linear_step_m_s: 0.005, angular_step_rad_s: 0.05, max_linear_speed_m_s: "
      "0.05, max_angular_speed_rad_s: 0.5}\n";
  try {
    ParseTeleopConfig(yaml, "t.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml: gamepad.linear.axis"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace occ::teleop
