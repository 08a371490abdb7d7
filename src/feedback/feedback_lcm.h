// LCM conversion for the feedback node; the controller never sees generated types.
#pragma once

#include "feedback/feedback_controller.h"
#include "occ/feedback_status_t.hpp"
#include "occ/wheel_speeds_t.hpp"
#include "occ/wheel_state_t.hpp"

namespace occ::feedback {

WheelState FromLcm(const occ::wheel_state_t& msg);
Speeds FromLcm(const occ::wheel_speeds_t& msg);
occ::wheel_speeds_t ToLcm(const Speeds& speeds);
occ::feedback_status_t ToLcm(const Status& status, const Speeds& tick, Mode mode);

}  // namespace occ::feedback
