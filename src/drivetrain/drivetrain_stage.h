// The drivetrain manager as a stage (common/stage.h): --config, --calibration, --setpoint-channel,
// --setpoint-sync-wait-s, each under the host's prefix, and the node they configure.
#pragma once

#include <memory>

#include "common/stage.h"

namespace occ::drivetrain {

std::unique_ptr<Stage> MakeDrivetrainStage();

}  // namespace occ::drivetrain
