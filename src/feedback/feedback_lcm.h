// LCM conversion for the feedback node; the controller never sees generated types. Wheel
// state and set-points convert with common/stage_lcm.h.
#pragma once

#include "common/stage_lcm.h"
#include "feedback/feedback_controller.h"
#include "occ/feedback_status_t.hpp"

namespace occ::feedback {

occ::feedback_status_t ToLcm(const Status& status, const WheelSetpoints& tick, Mode mode);

}  // namespace occ::feedback
