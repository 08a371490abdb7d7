// The control modes of the demo, the tests and occ_compose_run, defined once: which stages
// run and in which mode. tools/demo.sh reads this table through `occ_compose_run
// --list-modes`, which prints it with the graph variables of config/graphs/sim.yaml.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "compose/composition.h"

namespace occ::compose {

struct ControlMode {
  const char* name;
  Stages stages;
};

// uncontrolled, ff_thesis, ff_exact, fb_thesis, fb, ff_fb, in the demo's order.
const std::vector<ControlMode>& ControlModes();

// The stages of the mode named `name`; empty for an unknown name.
std::optional<Stages> FindMode(const std::string& name);

// Stages by name, for code that names a mode the table must hold (throws otherwise).
Stages ModeStages(const std::string& name);

// One line per mode: name FF_ENABLED FF_MODE FB_ENABLED FB_MODE FB_INPUT DT_INPUT, the
// values of config/graphs/sim.yaml's variables that wire the mode's stages.
std::string GraphVariablesTable();

}  // namespace occ::compose
