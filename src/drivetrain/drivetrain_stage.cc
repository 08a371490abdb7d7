#include "drivetrain/drivetrain_stage.h"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "common/node_flags.h"
#include "drivetrain/drivetrain_node.h"

namespace occ::drivetrain {

void DrivetrainStage::AddFlags(CLI::App& app, const std::string& prefix) {
  app.add_option("--" + prefix + "config", config_file_, "drivetrain config")
      ->capture_default_str();
  app.add_option("--" + prefix + "calibration", calibration_,
                 "per-motor calibration YAML (sign, torque gain); see src/drivetrain/README.md");
  app.add_option("--" + prefix + "setpoint-channel", setpoint_channel_,
                 "channel of the final wheel set-points (OCC_WHEEL_PLAN without ff/fb)")
      ->capture_default_str();
  AddSyncWaitFlag(app, "--" + prefix + "setpoint-sync-wait-s", "setpoint_sync_wait_s",
                  &sync_wait_s_);
}

void DrivetrainStage::Load(const RobotConfig& robot) {
  DrivetrainConfig c = LoadDrivetrainConfig(config_file_);
  if (sync_wait_s_ >= 0.0) c.setpoint_sync_wait_s = sync_wait_s_;
  DrivetrainModel m = ModelFromRobot(robot);
  if (!calibration_.empty()) m = LoadCalibration(calibration_, m);
  config_ = c;
  model_ = m;
}

std::unique_ptr<StageNode> DrivetrainStage::Make(lcm::LCM& lcm, int queue) const {
  const DrivetrainModel& m = model_.value();
  for (int i = 0; i < kNumWheels; ++i) {
    spdlog::info("drivetrain: motor {}: sign {:+.0f}, torque gain {:.4f} N m/A", i,
                 m.motors[i].sign, m.motors[i].torque_gain_nm_a);
  }
  spdlog::info("drivetrain: set-points from {}, gear {}, hold after {} ms", setpoint_channel_,
               m.gear_ratio, 1e3 * config_->setpoint_timeout_s);
  return std::make_unique<DrivetrainNode>(lcm, *config_, m, setpoint_channel_, queue);
}

}  // namespace occ::drivetrain
