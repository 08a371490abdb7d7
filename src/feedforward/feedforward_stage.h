// Feedforward as a stage (common/stage.h): --config, --mode, --input, --output, each under the
// host's prefix, and the node they configure.
#pragma once

#include <memory>

#include "common/stage.h"

namespace occ::ff {

std::unique_ptr<Stage> MakeFeedforwardStage();

}  // namespace occ::ff
