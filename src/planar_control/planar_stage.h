// Planar control as a stage (common/stage.h): --config, --teleop-sync-from-start,
// --teleop-sync-wait-s, each under the host's prefix, and the node they configure.
#pragma once

#include <memory>

#include "common/stage.h"

namespace occ::planar {

std::unique_ptr<Stage> MakePlanarStage();

}  // namespace occ::planar
