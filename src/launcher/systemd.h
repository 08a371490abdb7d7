// Writes one systemd service unit per node of a host, chained in start order, and one for
// the recorder (lcm-logger) when the graph records.
#pragma once

#include <string>
#include <vector>

#include "launcher/graph.h"

namespace occ::launch {

struct SystemdOptions {
  std::string host;      // whose nodes ("" = all)
  std::string dir;       // where the units go
  std::string repo_dir;  // ${REPO}: the checkout or the install's share folder
  std::string bin_dir;   // the nodes' binaries
  std::string logger;    // lcm-logger's path
  std::string user;      // User= of every unit
};

// Returns the paths written. Throws std::runtime_error if DIR cannot be written.
std::vector<std::string> EmitSystemdUnits(const Graph& graph, const SystemdOptions& options);

}  // namespace occ::launch
