// LCM <-> feedforward library types (docs/STYLE.md 3).
#pragma once

#include "feedforward/feedforward_controller.h"
#include "occ/feedforward_status_t.hpp"
#include "occ/obstacle_t.hpp"
#include "occ/wheel_speeds_t.hpp"
#include "occ/wheel_state_t.hpp"

namespace occ::ff {

WheelSpeeds FromLcm(const occ::wheel_speeds_t& msg);
WheelState FromLcm(const occ::wheel_state_t& msg);
Obstacle FromLcm(const occ::obstacle_t& msg);
occ::wheel_speeds_t ToLcm(const WheelSpeeds& s, int64_t seq, int64_t utime);
occ::feedforward_status_t ToLcm(const Status& s, int64_t seq, int64_t utime);

}  // namespace occ::ff
