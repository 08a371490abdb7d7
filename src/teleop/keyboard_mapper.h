// Keyboard teleop logic: key presses step the speeds. A terminal reports presses but
// not releases, so the keyboard's deadman is "armed": any motion key arms it, space
// (or x) stops and disarms, q / ESC / Ctrl-C quits (the node then sends a stop). Pure.
//   w / s   linear speed +/- one step        a / d   angular speed +/- one step (a = left)
//   x       zero both speeds, stay armed     space   stop: zero and disarm
#pragma once

#include <string>

namespace occ::teleop {

// Terminal bytes -> keys: the arrow keys' escape sequences (ESC [ A/B/C/D) become
// w/s/d/a; a lone ESC stays ESC (27).
std::string TranslateKeys(const std::string& bytes);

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
