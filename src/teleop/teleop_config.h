// config/teleop.yaml: publish rate, gamepad mapping and action buttons, keyboard steps,
// the operator's announcements.
#pragma once

#include <string>

#include "teleop/gamepad_mapper.h"
#include "teleop/keyboard_mapper.h"

namespace occ::teleop {

struct GamepadConfig {
  std::string device = "/dev/input/event0";
  GamepadMapping mapping;
  double reconnect_period_s = 1.0;
};

struct TeleopConfig {
  double publish_rate_hz = 20.0;  // gamepad, keyboard and wall-clock missions
  GamepadConfig gamepad;
  KeyboardConfig keyboard;
  AnnounceConfig announce;  // the gamepad's and keyboard's announcements
};

// Axis and button names are evdev names (ABS_Y, BTN_TL), resolved with libevdev.
// Throws ConfigError naming file, key and value.
TeleopConfig LoadTeleopConfig(const std::string& path);
TeleopConfig ParseTeleopConfig(const std::string& yaml, const std::string& origin);

}  // namespace occ::teleop
