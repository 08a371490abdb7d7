// Planar control as a stage (common/stage.h): its flags, files and node.
#pragma once

#include <optional>
#include <string>

#include "common/stage.h"
#include "planar_control/planar_controller.h"

namespace occ::planar {

class PlanarStage : public Stage {
 public:
  std::string name() const override { return "planar_control"; }
  // --<prefix>config, --<prefix>teleop-sync-from-start, --<prefix>teleop-sync-wait-s.
  void AddFlags(CLI::App& app, const std::string& prefix) override;
  void Load(const RobotConfig& robot) override;
  std::unique_ptr<StageNode> Make(lcm::LCM& lcm, int queue) const override;

 private:
  std::string config_file_ = "config/planar_control.yaml";
  bool sync_from_start_ = false;
  double sync_wait_s_ = -1.0;  // < 0: the config's
  std::optional<PlanarConfig> config_;
};

}  // namespace occ::planar
