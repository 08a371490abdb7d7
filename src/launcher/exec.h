// The last step of every child the launcher forks (a node, a recorder, a node's check).
#pragma once

#include <string>
#include <vector>

namespace occ::launch {

// In a forked child: sets LCM_DEFAULT_URL to `lcm_url` and execs `argv` (argv[0] searched
// on PATH when it has no '/'). Never returns: exit 127, naming the binary, if exec fails.
[[noreturn]] void ExecChild(const std::vector<std::string>& argv, const std::string& lcm_url);

}  // namespace occ::launch
