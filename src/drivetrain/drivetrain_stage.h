// The drivetrain manager as a stage (common/stage.h): its flags, files and node.
#pragma once

#include <optional>
#include <string>

#include "common/node.h"
#include "common/stage.h"
#include "drivetrain/drivetrain_manager.h"

namespace occ::drivetrain {

class DrivetrainStage : public Stage {
 public:
  std::string name() const override { return "drivetrain"; }
  // --<prefix>config, --<prefix>calibration, --<prefix>setpoint-channel,
  // --<prefix>setpoint-sync-wait-s.
  void AddFlags(CLI::App& app, const std::string& prefix) override;
  void Load(const RobotConfig& robot) override;
  std::unique_ptr<StageNode> Make(lcm::LCM& lcm, int queue) const override;

 private:
  std::string config_file_ = "config/drivetrain.yaml";
  std::string calibration_;  // "": the robot file's motor constants
  std::string setpoint_channel_ = channel::kWheelFb;
  double sync_wait_s_ = -1.0;  // < 0: the config's
  std::optional<DrivetrainConfig> config_;
  std::optional<DrivetrainModel> model_;
};

}  // namespace occ::drivetrain
