// LCM conversion for the motor bridge (docs/STYLE.md 3): the bridge logic never sees
// generated types.
#pragma once

#include <string>

#include "common/stage_lcm.h"
#include "motor_bridge/motor_bridge.h"
#include "occ/can_status_t.hpp"
#include "occ/motor_cmd_t.hpp"
#include "occ/motor_state_t.hpp"

namespace occ::motor_bridge {

occ::motor_state_t ToLcm(const MotorState& s);
occ::can_status_t ToLcm(const CanStatus& s, const std::string& interface, int64_t utime);

}  // namespace occ::motor_bridge
