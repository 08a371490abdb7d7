// LCM conversion for planar control (docs/STYLE.md 3): the controller never sees generated types.
#pragma once

#include <string>

#include "occ/teleop_t.hpp"
#include "occ/wheel_speeds_t.hpp"
#include "planar_control/planar_controller.h"

namespace occ::planar {

TeleopCommand FromLcm(const occ::teleop_t& msg);
// The plan for the tick (seq, utime); stage "plan".
occ::wheel_speeds_t ToLcm(const PlanarOutput& out, int64_t seq, int64_t utime);

}  // namespace occ::planar
