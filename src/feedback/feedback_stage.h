// Feedback as a stage (common/stage.h): --config, --calibration, --mode, --input, --output, each
// under the host's prefix, and the node they configure.
#pragma once

#include <memory>

#include "common/stage.h"

namespace occ::feedback {

std::unique_ptr<Stage> MakeFeedbackStage();

}  // namespace occ::feedback
