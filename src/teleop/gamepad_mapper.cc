#include "teleop/gamepad_mapper.h"

#include <linux/input.h>

#include <algorithm>
#include <cmath>

namespace occ::teleop {

double NormalizeAxis(int value, int min, int max, double deadzone) {
  if (max <= min) return 0.0;
  const double centre = 0.5 * (static_cast<double>(min) + static_cast<double>(max));
  const double half = 0.5 * (static_cast<double>(max) - static_cast<double>(min));
  const double n = std::clamp((static_cast<double>(value) - centre) / half, -1.0, 1.0);
  if (std::abs(n) <= deadzone) return 0.0;
  return std::copysign((std::abs(n) - deadzone) / (1.0 - deadzone), n);
}

void GamepadMapper::SetAxisRange(int code, int min, int max) { ranges_[code] = {min, max}; }

double GamepadMapper::Axis(const AxisMapping& a) const {
  const auto range = ranges_.find(a.code);
  const auto value = pending_axes_.find(a.code);
  if (range == ranges_.end() || value == pending_axes_.end()) return 0.0;
  return a.scale *
         NormalizeAxis(value->second, range->second.first, range->second.second, a.deadzone);
}

void GamepadMapper::OnEvent(int type, int code, int value) {
  if (type == EV_ABS) {
    pending_axes_[code] = value;
  } else if (type == EV_KEY && code == mapping_.deadman_button) {
    pending_deadman_ = value != 0;  // 1 = press, 2 = autorepeat, 0 = release
    if (pending_deadman_ && value == 1) dropped_ = false;
  } else if (type == EV_KEY && value == 1 && mapping_.buttons.count(code)) {
    const Action a = mapping_.buttons.at(code);
    if (!dropped_ || a == Action::kEstop) pending_actions_.push_back(a);
  } else if (type == EV_SYN && code == SYN_DROPPED) {
    dropped_ = true;
    command_ = PadCommand{};
  } else if (type == EV_SYN && code == SYN_REPORT) {
    command_.linear_speed_m_s = Axis(mapping_.linear);
    command_.angular_speed_rad_s = Axis(mapping_.angular);
    command_.deadman = pending_deadman_ && !dropped_;
    actions_.insert(actions_.end(), pending_actions_.begin(), pending_actions_.end());
    pending_actions_.clear();
  }
}

std::vector<Action> GamepadMapper::TakeActions() {
  std::vector<Action> out;
  out.swap(actions_);
  return out;
}

void GamepadMapper::Reset() {
  pending_axes_.clear();
  pending_deadman_ = false;
  dropped_ = false;
  command_ = PadCommand{};
  pending_actions_.clear();
  actions_.clear();
}

}  // namespace occ::teleop
