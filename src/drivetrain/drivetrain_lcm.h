// LCM conversion for the drivetrain manager (docs/STYLE.md 3).
#pragma once

#include "drivetrain/drivetrain_manager.h"
#include "occ/motor_cmd_t.hpp"
#include "occ/motor_state_t.hpp"
#include "occ/wheel_speeds_t.hpp"
#include "occ/wheel_state_t.hpp"

namespace occ::drivetrain {

MotorState FromLcm(const occ::motor_state_t& msg);
WheelSetpoint FromLcm(const occ::wheel_speeds_t& msg);
occ::wheel_state_t ToLcm(const WheelState& w);
occ::motor_cmd_t ToLcm(const MotorCommand& c);

}  // namespace occ::drivetrain
