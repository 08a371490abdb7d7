// Writes one systemd service unit per node of a host, chained in start order.
#pragma once

#include <string>
#include <vector>

#include "launcher/graph.h"

namespace occ::launch {

// Returns the paths written. Throws std::runtime_error if DIR cannot be written.
std::vector<std::string> EmitSystemdUnits(const Graph& graph, const std::string& host,
                                          const std::string& dir, const std::string& repo_dir,
                                          const std::string& bin_dir);

}  // namespace occ::launch
