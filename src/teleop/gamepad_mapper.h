// Gamepad event mapping: Linux input events (EV_ABS axes, EV_KEY buttons, EV_SYN) ->
// teleop command. Pure: fed with (type, code, value) triples as struct input_event
// carries them, so it is tested with recorded event sequences; gamepad_device.h reads
// them from a real device with libevdev.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "teleop/operator_actions.h"

namespace occ::teleop {

struct AxisMapping {
  int code = 0;           // EV_ABS code, e.g. ABS_Y
  double scale = 0.0;     // output at full positive deflection (negative inverts) [m/s or rad/s]
  double deadzone = 0.1;  // fraction of half the range around the centre that reads 0
};

struct GamepadMapping {
  AxisMapping linear;             // -> linear_speed_m_s
  AxisMapping angular;            // -> angular_speed_rad_s
  int deadman_button = 0;         // EV_KEY code, e.g. BTN_TL; held = move
  std::map<int, Action> buttons;  // EV_KEY code -> the operator action of a press
};

struct PadCommand {
  double linear_speed_m_s = 0.0;
  double angular_speed_rad_s = 0.0;
  bool deadman = false;
};

// Axis value in [min, max] -> [-1, 1] with the dead zone removed and the rest rescaled
// so the output is continuous at its edge.
double NormalizeAxis(int value, int min, int max, double deadzone);

class GamepadMapper {
 public:
  explicit GamepadMapper(const GamepadMapping& mapping) : mapping_(mapping) {}

  // Axis range from the device (struct input_absinfo); an axis without a range reads 0.
  void SetAxisRange(int code, int min, int max);
  // One event; values become visible at the next EV_SYN/SYN_REPORT (the kernel's frame).
  // SYN_DROPPED releases the deadman until the button is pressed again.
  void OnEvent(int type, int code, int value);
  // The command of the last complete frame.
  PadCommand command() const { return command_; }
  // The actions pressed (value 1) in the frames completed since the last call, in order.
  // After a SYN_DROPPED, until the deadman is pressed again, only e-stops pass: libevdev's
  // state replay reports held buttons as presses.
  std::vector<Action> TakeActions();
  // Back to rest (device lost or reopened): the deadman needs a new press.
  void Reset();

 private:
  double Axis(const AxisMapping& a) const;

  GamepadMapping mapping_;
  std::map<int, std::pair<int, int>> ranges_;
  std::map<int, int> pending_axes_;
  bool pending_deadman_ = false;
  bool dropped_ = false;
  PadCommand command_;
  std::vector<Action> pending_actions_, actions_;
};

}  // namespace occ::teleop
