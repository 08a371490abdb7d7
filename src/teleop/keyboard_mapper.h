// Keyboard teleop logic: key presses step the speeds. A terminal reports presses but
// not releases, so the keyboard's deadman is "armed": any motion key arms it, space
// (or x) stops and disarms, q / ESC / Ctrl-C quits (the node then sends a stop). Pure.
//   w / s   linear speed +/- one step        a / d   angular speed +/- one step (a = left)
//   x       zero both speeds, stay armed     space   stop: zero and disarm
// Operator actions (operator_actions.h), KeyAction():
//   1 concave 90   2 concave 135   3 convex 270   4 I-profile   c cancel the last announcement
//   e E-STOP (also stops and disarms)            R (shift-r) release the keyboard's e-stop
#pragma once

#include <optional>
#include <string>

#include "teleop/operator_actions.h"

namespace occ::teleop {

// Terminal bytes -> keys: the arrow keys' escape sequences (ESC [ A/B/C/D) become
// w/s/d/a; a lone ESC stays ESC (27).
std::string TranslateKeys(const std::string& bytes);

// The operator action of a key, if it has one.
std::optional<Action> KeyAction(char key);

struct KeyboardConfig {
  double linear_step_m_s = 0.005;
  double angular_step_rad_s = 0.05;
  double max_linear_speed_m_s = 0.05;
  double max_angular_speed_rad_s = 0.5;
};

struct KeyCommand {
  double linear_speed_m_s = 0.0;
  double angular_speed_rad_s = 0.0;
  bool deadman = false;
};

enum class KeyResult { kIgnored, kChanged, kQuit };

class KeyboardMapper {
 public:
  explicit KeyboardMapper(const KeyboardConfig& config) : config_(config) {}
  KeyResult OnKey(char key);
  KeyCommand command() const { return command_; }

 private:
  void Step(double* value, double step, double max);

  KeyboardConfig config_;
  KeyCommand command_;
};

}  // namespace occ::teleop
