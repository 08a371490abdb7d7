// Loads config/feedforward.yaml (through occ::ConfigReader) and the robot geometry.
#pragma once

#include <string>

#include "common/robot_config.h"
#include "feedforward/feedforward_controller.h"

namespace occ::ff {

// Throws ConfigError naming file, key and value.
FeedforwardConfig LoadConfig(const std::string& path, const RobotConfig& robot);
FeedforwardConfig ParseConfig(const std::string& yaml, const std::string& origin,
                              const RobotConfig& robot);
// "exact", "thesis-time", "thesis-travel"; nullopt otherwise.
std::optional<Mode> ParseMode(const std::string& name);

}  // namespace occ::ff
