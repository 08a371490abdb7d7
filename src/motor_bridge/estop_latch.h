// The e-stop latch file: an engaged e-stop outlives the bridge process, so a respawned
// bridge starts with the drives stopped for the same holders. One holder per line; no
// file means released. Written to FILE.tmp and renamed, so a crash never leaves half.
#pragma once

#include <string>
#include <vector>

namespace occ::motor_bridge {

// Writes `holders` (removes the file when empty). Throws std::runtime_error naming the file.
void SaveEstopLatch(const std::string& path, const std::vector<std::string>& holders);
// The holders in the file; none when it does not exist.
std::vector<std::string> LoadEstopLatch(const std::string& path);

}  // namespace occ::motor_bridge
