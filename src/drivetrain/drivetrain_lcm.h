// LCM conversion for the drivetrain manager (docs/STYLE.md 3). Wheel state, set-points
// and motor commands convert with common/stage_lcm.h.
#pragma once

#include "common/stage_lcm.h"
#include "drivetrain/drivetrain_manager.h"
#include "occ/motor_state_t.hpp"

namespace occ::drivetrain {

MotorState FromLcm(const occ::motor_state_t& msg);

}  // namespace occ::drivetrain
