#include "teleop/keyboard_mapper.h"

#include <algorithm>
#include <cmath>

namespace occ::teleop {

std::string TranslateKeys(const std::string& bytes) {
  std::string out;
  for (size_t i = 0; i < bytes.size(); ++i) {
    const bool arrow = bytes[i] == 27 && i + 2 < bytes.size() && bytes[i + 1] == '[';
    if (!arrow) {
      out += bytes[i];
      continue;
    }
    switch (bytes[i + 2]) {
      case 'A':
        out += 'w';
        break;
      case 'B':
        out += 's';
        break;
      case 'C':
        out += 'd';
        break;
      case 'D':
        out += 'a';
        break;
      default:
        break;  // other sequences (function keys) are ignored
    }
    i += 2;
  }
  return out;
}

std::optional<Action> KeyAction(char key) {
  switch (key) {
    case '1':
      return Action::kConcave90;
    case '2':
      return Action::kConcave135;
    case '3':
      return Action::kConvex270;
    case '4':
      return Action::kIProfile;
    case 'c':
      return Action::kCancel;
    case 'e':
      return Action::kEstop;
    case 'R':
      return Action::kRelease;
    default:
      return std::nullopt;
  }
}

void KeyboardMapper::Step(double* value, double step, double max) {
  // Snap to the step grid so that repeated presses return exactly to zero.
  const double n = std::round((*value + step) / std::abs(step));
  *value = std::clamp(n * std::abs(step), -max, max);
  command_.deadman = true;
}

KeyResult KeyboardMapper::OnKey(char key) {
  switch (key) {
    case 'w':
      Step(&command_.linear_speed_m_s, config_.linear_step_m_s, config_.max_linear_speed_m_s);
      return KeyResult::kChanged;
    case 's':
      Step(&command_.linear_speed_m_s, -config_.linear_step_m_s, config_.max_linear_speed_m_s);
      return KeyResult::kChanged;
    case 'a':
      Step(&command_.angular_speed_rad_s, config_.angular_step_rad_s,
           config_.max_angular_speed_rad_s);
      return KeyResult::kChanged;
    case 'd':
      Step(&command_.angular_speed_rad_s, -config_.angular_step_rad_s,
           config_.max_angular_speed_rad_s);
      return KeyResult::kChanged;
    case 'x':
      command_.linear_speed_m_s = 0.0;
      command_.angular_speed_rad_s = 0.0;
      return KeyResult::kChanged;
    case ' ':
      command_ = KeyCommand{};
      return KeyResult::kChanged;
    case 'q':
    case 27:  // ESC
    case 3:   // Ctrl-C in raw mode
      command_ = KeyCommand{};
      return KeyResult::kQuit;
    default:
      return KeyResult::kIgnored;
  }
}

}  // namespace occ::teleop
