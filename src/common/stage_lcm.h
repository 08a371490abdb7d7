// LCM conversion of the stage values (stage_types.h), one pair each (docs/STYLE.md 3).
#pragma once

#include "common/stage_types.h"
#include "occ/motor_cmd_t.hpp"
#include "occ/wheel_speeds_t.hpp"
#include "occ/wheel_state_t.hpp"

namespace occ {

WheelState FromLcm(const occ::wheel_state_t& msg);
occ::wheel_state_t ToLcm(const WheelState& w);

WheelSetpoints FromLcm(const occ::wheel_speeds_t& msg);
// `stage`: wheel_speeds_t.stage, the stage that wrote them ("plan", "feedforward", ...).
occ::wheel_speeds_t ToLcm(const WheelSetpoints& s, const char* stage);

MotorCommand FromLcm(const occ::motor_cmd_t& msg);
occ::motor_cmd_t ToLcm(const MotorCommand& c);

}  // namespace occ
