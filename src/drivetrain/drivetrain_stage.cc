#include "drivetrain/drivetrain_stage.h"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "common/node.h"
#include "common/node_flags.h"
#include "common/share.h"
#include "drivetrain/drivetrain_manager.h"
#include "drivetrain/drivetrain_node.h"

namespace occ::drivetrain {

namespace {

class DrivetrainStage final : public Stage {
 public:
  std::string name() const override { return "drivetrain"; }
  void AddFlags(CLI::App& app, const std::string& prefix) override {
    AddConfigFlag(app, prefix, &config_file_, "drivetrain config");
    app.add_option("--" + prefix + "calibration", calibration_,
                   "per-motor calibration YAML (sign, torque gain); see src/drivetrain/README.md");
    app.add_option("--" + prefix + "setpoint-channel", setpoint_channel_,
                   "channel of the final wheel set-points (OCC_WHEEL_PLAN without ff/fb)")
        ->capture_default_str();
    AddSyncWaitFlag(app, "--" + prefix + "setpoint-sync-wait-s", "setpoint_sync_wait_s",
                    &sync_wait_s_);
  }
  void Load(const RobotConfig& robot) override {
    DrivetrainConfig c = LoadDrivetrainConfig(config_file_);
    if (sync_wait_s_ >= 0.0) c.setpoint_sync_wait_s = sync_wait_s_;
    DrivetrainModel m = ModelFromRobot(robot);
    if (!calibration_.empty()) m = LoadCalibration(calibration_, m);
    config_ = c;
    model_ = m;
  }
  std::unique_ptr<StageNode> Make(lcm::LCM& lcm, int queue) const override {
    const DrivetrainModel& m = model_.value();
    for (int i = 0; i < kNumWheels; ++i) {
      spdlog::info("drivetrain: motor {}: sign {:+.0f}, torque gain {:.4f} N m/A", i,
                   m.motors[i].sign, m.motors[i].torque_gain_nm_a);
    }
    spdlog::info("drivetrain: set-points from {}, gear {}, hold after {} ms", setpoint_channel_,
                 m.gear_ratio, 1e3 * config_->setpoint_timeout_s);
    return std::make_unique<DrivetrainNode>(lcm, *config_, m, setpoint_channel_, queue);
  }

 private:
  std::string config_file_ = occ::ResolveShared("config/drivetrain.yaml");
  std::string calibration_;  // "": the robot file's motor constants
  std::string setpoint_channel_ = channel::kWheelFb;
  double sync_wait_s_ = -1.0;  // < 0: the config's
  std::optional<DrivetrainConfig> config_;
  std::optional<DrivetrainModel> model_;
};

}  // namespace

std::unique_ptr<Stage> MakeDrivetrainStage() { return std::make_unique<DrivetrainStage>(); }

}  // namespace occ::drivetrain
