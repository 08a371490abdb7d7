// Network isolation of simulation graphs (docs/DESIGN.md §4): a graph with a simulator runs
// in a private network namespace whose only interface is lo, so that its LCM traffic
// can never reach a real robot.
#pragma once

#include <string>
#include <vector>

#include "common/node.h"  // InPrivateNetwork()

namespace occ::launch {

// Re-executes `argv` inside a new network namespace with lo up and multicast routed on
// it: as root with unshare -n, otherwise through an unprivileged user namespace
// (unshare -rn) where the kernel allows it. Returns only on failure, with the reason.
std::string ReexecIsolated(const std::vector<std::string>& argv);

}  // namespace occ::launch
