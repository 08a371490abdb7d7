#include "compose/modes.h"

#include <sstream>
#include <stdexcept>

#include "common/node.h"

namespace occ::compose {

const std::vector<ControlMode>& ControlModes() {
  using FbMode = feedback::Mode;
  static const std::vector<ControlMode> modes = {
      {"uncontrolled", Stages{}},
      {"ff_thesis", Stages{true, ff::Mode::kThesisTime, false, FbMode::kDefault}},
      {"ff_exact", Stages{true, ff::Mode::kExact, false, FbMode::kDefault}},
      {"fb_thesis", Stages{false, ff::Mode::kExact, true, FbMode::kThesis}},
      {"fb", Stages{false, ff::Mode::kExact, true, FbMode::kDefault}},
      {"ff_fb", Stages{true, ff::Mode::kExact, true, FbMode::kDefault}},
  };
  return modes;
}

std::optional<Stages> FindMode(const std::string& name) {
  for (const ControlMode& m : ControlModes()) {
    if (name == m.name) return m.stages;
  }
  return std::nullopt;
}

Stages ModeStages(const std::string& name) {
  const std::optional<Stages> s = FindMode(name);
  if (!s) throw std::invalid_argument("no control mode named '" + name + "'");
  return *s;
}

std::string GraphVariablesTable() {
  std::ostringstream o;
  for (const ControlMode& m : ControlModes()) {
    const Stages& s = m.stages;
    const char* fb_input = s.feedforward ? channel::kWheelFf : channel::kWheelPlan;
    const char* dt_input = s.feedback ? channel::kWheelFb : fb_input;
    o << m.name << ' ' << (s.feedforward ? "true" : "false") << ' ' << ff::ToString(s.ff_mode)
      << ' ' << (s.feedback ? "true" : "false") << ' '
      << (s.fb_mode == feedback::Mode::kThesis ? "thesis" : "default") << ' ' << fb_input << ' '
      << dt_input << '\n';
  }
  return o.str();
}

}  // namespace occ::compose
