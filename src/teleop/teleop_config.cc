#include "teleop/teleop_config.h"

#include <libevdev/libevdev.h>
#include <linux/input.h>

#include "common/config.h"

namespace occ::teleop {
namespace {

int EventCode(const ConfigReader& c, const std::string& key, unsigned type) {
  const std::string name = c.GetString(key);
  const int code = libevdev_event_code_from_name(type, name.c_str());
  if (code < 0) {
    c.Fail(key, "value '" + name + "' is not an evdev " +
                    std::string(type == EV_ABS ? "axis (e.g. ABS_Y)" : "button (e.g. BTN_TL)"));
  }
  return code;
}

AxisMapping ReadAxis(const ConfigReader& c, const std::string& scale_key, double max_scale) {
  AxisMapping a;
  a.code = EventCode(c, "axis", EV_ABS);
  a.scale = c.GetDouble(scale_key, Range::Closed(-max_scale, max_scale));
  a.deadzone = c.GetDouble("deadzone", a.deadzone, {0.0, 1.0, false, true});
  c.Finish();
  return a;
}

// buttons: {BTN_SOUTH: concave_90, ...}: evdev button -> action; the deadman is not one.
std::map<int, Action> ReadButtons(const ConfigReader& c, int deadman) {
  std::map<int, Action> buttons;
  for (const std::string& name : c.Keys()) {
    const int code = libevdev_event_code_from_name(EV_KEY, name.c_str());
    if (code < 0) c.Fail(name, "is not an evdev button name (e.g. BTN_SOUTH)");
    if (code == deadman) c.Fail(name, "is the deadman button; it cannot also be an action");
    const std::string action = c.GetString(name);
    const std::optional<Action> a = ActionFromName(action);
    if (!a) c.Fail(name, "value '" + action + "' is not an action (" + ActionNames() + ")");
    buttons[code] = *a;
  }
  return buttons;
}

GamepadConfig ReadGamepad(const ConfigReader& c) {
  GamepadConfig g;
  g.device = c.GetString("device", g.device);
  g.mapping.linear = ReadAxis(c.Child("linear"), "scale_m_s", 1.0);
  g.mapping.angular = ReadAxis(c.Child("angular"), "scale_rad_s", 10.0);
  g.mapping.deadman_button = EventCode(c, "deadman_button", EV_KEY);
  if (c.HasChild("buttons")) {
    g.mapping.buttons = ReadButtons(c.Child("buttons"), g.mapping.deadman_button);
  }
  g.reconnect_period_s =
      c.GetDouble("reconnect_period_s", g.reconnect_period_s, Range::Closed(0.05, 60.0));
  c.Finish();
  return g;
}

KeyboardConfig ReadKeyboard(const ConfigReader& c) {
  KeyboardConfig k;
  k.linear_step_m_s = c.GetDouble("linear_step_m_s", Range::Closed(1e-4, 0.1));
  k.angular_step_rad_s = c.GetDouble("angular_step_rad_s", Range::Closed(1e-3, 1.0));
  k.max_linear_speed_m_s = c.GetDouble("max_linear_speed_m_s", Range::Closed(1e-3, 1.0));
  k.max_angular_speed_rad_s = c.GetDouble("max_angular_speed_rad_s", Range::Closed(1e-3, 10.0));
  c.Finish();
  return k;
}

AnnounceConfig ReadAnnounce(const ConfigReader& c) {
  AnnounceConfig a;
  a.distance_m = c.GetDouble("distance_m", a.distance_m, Range::Closed(0.0, 2.0));
  a.iprofile_size_m = c.GetDouble("iprofile_size_m", a.iprofile_size_m, Range::Closed(1e-3, 0.5));
  c.Finish();
  return a;
}

TeleopConfig ReadConfig(const ConfigReader& c) {
  TeleopConfig t;
  if (c.HasChild("announce")) t.announce = ReadAnnounce(c.Child("announce"));
  t.publish_rate_hz = c.GetDouble("publish_rate_hz", Range::Closed(1.0, 1000.0));
  t.gamepad = ReadGamepad(c.Child("gamepad"));
  t.keyboard = ReadKeyboard(c.Child("keyboard"));
  c.Finish();
  return t;
}

}  // namespace

TeleopConfig LoadTeleopConfig(const std::string& path) {
  return ReadConfig(ConfigReader::FromFile(path));
}

TeleopConfig ParseTeleopConfig(const std::string& yaml, const std::string& origin) {
  return ReadConfig(ConfigReader::FromString(yaml, origin));
}

}  // namespace occ::teleop
