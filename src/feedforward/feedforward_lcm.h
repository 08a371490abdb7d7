// LCM <-> feedforward library types (docs/STYLE.md 3). Wheel state and set-points
// convert with common/stage_lcm.h.
#pragma once

#include "common/stage_lcm.h"
#include "feedforward/feedforward_controller.h"
#include "occ/feedforward_status_t.hpp"
#include "occ/obstacle_t.hpp"

namespace occ::ff {

Obstacle FromLcm(const occ::obstacle_t& msg);
occ::feedforward_status_t ToLcm(const Status& s, int64_t seq, int64_t utime);

}  // namespace occ::ff
