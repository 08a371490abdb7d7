// Gamepad event mapping, fed with recorded struct input_event sequences (type, code,
// value in the order the kernel delivers them from an Xbox-style pad, whose sticks the
// xpad driver reports in -32768..32767).
#include "teleop/gamepad_mapper.h"

#include <gtest/gtest.h>
#include <linux/input.h>

#include <vector>

namespace occ::teleop {
namespace {

GamepadMapping Mapping() {
  GamepadMapping m;
  m.linear = {ABS_Y, -0.04, 0.1};
  m.angular = {ABS_X, -0.5, 0.1};
  m.deadman_button = BTN_TL;
  return m;
}

GamepadMapper Pad() {
  GamepadMapper p(Mapping());
  p.SetAxisRange(ABS_X, -32768, 32767);
  p.SetAxisRange(ABS_Y, -32768, 32767);
  return p;
}

void Feed(GamepadMapper& p, const std::vector<input_event>& events) {
  for (const input_event& e : events) p.OnEvent(e.type, e.code, e.value);
}

input_event Ev(int type, int code, int value) {
  input_event e{};
  e.type = static_cast<__u16>(type);
  e.code = static_cast<__u16>(code);
  e.value = value;
  return e;
}

TEST(NormalizeAxis, CentreAndDeadzoneReadZeroAndEndsReadOne) {
  EXPECT_EQ(NormalizeAxis(0, -32768, 32767, 0.1), 0.0);
  EXPECT_EQ(NormalizeAxis(3000, -32768, 32767, 0.1), 0.0);  // inside 10 %
  EXPECT_DOUBLE_EQ(NormalizeAxis(32767, -32768, 32767, 0.1), 1.0);
  EXPECT_DOUBLE_EQ(NormalizeAxis(-32768, -32768, 32767, 0.1), -1.0);
  // Continuous at the dead-zone edge, linear beyond: half way between edge and end.
  EXPECT_NEAR(NormalizeAxis(128, 0, 255, 0.0), 0.0039, 1e-3);
  EXPECT_NEAR(NormalizeAxis(static_cast<int>(127.5 + 0.55 * 127.5), 0, 255, 0.1), 0.5, 0.01);
  EXPECT_EQ(NormalizeAxis(5, 5, 5, 0.1), 0.0);  // degenerate range
}

TEST(GamepadMapper, StickForwardWithDeadmanHeldDrivesForward) {
  GamepadMapper p = Pad();
  Feed(p, {Ev(EV_KEY, BTN_TL, 1), Ev(EV_SYN, SYN_REPORT, 0), Ev(EV_ABS, ABS_Y, -32768),
           Ev(EV_SYN, SYN_REPORT, 0)});
  EXPECT_TRUE(p.command().deadman);
  EXPECT_DOUBLE_EQ(p.command().linear_speed_m_s, 0.04);
  EXPECT_EQ(p.command().angular_speed_rad_s, 0.0);
}

TEST(GamepadMapper, StickLeftTurnsLeft) {
  GamepadMapper p = Pad();
  Feed(p, {Ev(EV_KEY, BTN_TL, 1), Ev(EV_ABS, ABS_X, -32768), Ev(EV_SYN, SYN_REPORT, 0)});
  EXPECT_DOUBLE_EQ(p.command().angular_speed_rad_s, 0.5);  // positive = turn left
}

TEST(GamepadMapper, ValuesApplyOnlyAtTheEndOfTheKernelFrame) {
  GamepadMapper p = Pad();
  Feed(p, {Ev(EV_KEY, BTN_TL, 1), Ev(EV_ABS, ABS_Y, -32768)});
  EXPECT_FALSE(p.command().deadman);
  EXPECT_EQ(p.command().linear_speed_m_s, 0.0);
  Feed(p, {Ev(EV_SYN, SYN_REPORT, 0)});
  EXPECT_TRUE(p.command().deadman);
}

TEST(GamepadMapper, ReleasingTheDeadmanStopsAndOtherButtonsDoNot) {
  GamepadMapper p = Pad();
  Feed(p, {Ev(EV_KEY, BTN_TL, 1), Ev(EV_ABS, ABS_Y, -20000), Ev(EV_SYN, SYN_REPORT, 0),
           Ev(EV_KEY, BTN_SOUTH, 1), Ev(EV_SYN, SYN_REPORT, 0)});
  EXPECT_TRUE(p.command().deadman);
  Feed(p, {Ev(EV_KEY, BTN_TL, 0), Ev(EV_SYN, SYN_REPORT, 0)});
  EXPECT_FALSE(p.command().deadman);
}

TEST(GamepadMapper, DroppedEventsReleaseTheDeadmanUntilANewPress) {
  GamepadMapper p = Pad();
  Feed(p, {Ev(EV_KEY, BTN_TL, 1), Ev(EV_ABS, ABS_Y, -32768), Ev(EV_SYN, SYN_REPORT, 0)});
  ASSERT_TRUE(p.command().deadman);
  Feed(p, {Ev(EV_SYN, SYN_DROPPED, 0)});
  EXPECT_FALSE(p.command().deadman);
  Feed(p, {Ev(EV_ABS, ABS_Y, -32768), Ev(EV_SYN, SYN_REPORT, 0)});
  EXPECT_FALSE(p.command().deadman);  // still no fresh press
  Feed(p, {Ev(EV_KEY, BTN_TL, 0), Ev(EV_KEY, BTN_TL, 1), Ev(EV_SYN, SYN_REPORT, 0)});
  EXPECT_TRUE(p.command().deadman);
}

TEST(GamepadMapper, ResetAfterUnplugNeedsANewPressAndReadsSticksAsCentred) {
  GamepadMapper p = Pad();
  Feed(p, {Ev(EV_KEY, BTN_TL, 1), Ev(EV_ABS, ABS_Y, -32768), Ev(EV_SYN, SYN_REPORT, 0)});
  p.Reset();
  EXPECT_FALSE(p.command().deadman);
  Feed(p, {Ev(EV_SYN, SYN_REPORT, 0)});
  EXPECT_FALSE(p.command().deadman);
  EXPECT_EQ(p.command().linear_speed_m_s, 0.0);
}

TEST(GamepadMapper, AxisWithoutRangeReadsZero) {
  GamepadMapper p(Mapping());  // no SetAxisRange
  Feed(p, {Ev(EV_KEY, BTN_TL, 1), Ev(EV_ABS, ABS_Y, -32768), Ev(EV_SYN, SYN_REPORT, 0)});
  EXPECT_EQ(p.command().linear_speed_m_s, 0.0);
}

}  // namespace
}  // namespace occ::teleop
