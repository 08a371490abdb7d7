// Loads the feedback node's config (config/feedback.yaml), the robot file's rotor
// inertia and, optionally, the gain and margin from a calibration file.
#pragma once

#include <string>

#include "common/robot_config.h"
#include "feedback/feedback_controller.h"

namespace occ::feedback {

// Throws ConfigError naming file, key and value.
Config LoadConfig(const std::string& path, const RobotConfig& robot);
Config ParseConfig(const std::string& yaml, const std::string& origin, const RobotConfig& robot);
// Overrides kp, ki and margin with the `feedback:` section of a calibration file.
void ApplyCalibration(const std::string& path, Config* config);

}  // namespace occ::feedback
