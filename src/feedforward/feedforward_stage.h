// Feedforward as a stage (common/stage.h): its flags, files and node.
#pragma once

#include <optional>
#include <string>

#include "common/node.h"
#include "common/stage.h"
#include "feedforward/feedforward_controller.h"

namespace occ::ff {

class FeedforwardStage : public Stage {
 public:
  std::string name() const override { return "feedforward"; }
  // --<prefix>config, --<prefix>mode, --<prefix>input, --<prefix>output.
  void AddFlags(CLI::App& app, const std::string& prefix) override;
  void Load(const RobotConfig& robot) override;
  std::unique_ptr<StageNode> Make(lcm::LCM& lcm, int queue) const override;

 private:
  std::string config_file_ = "config/feedforward.yaml";
  std::string mode_;  // "": the config's
  std::string input_ = channel::kWheelPlan;
  std::string output_ = channel::kWheelFf;
  std::optional<FeedforwardConfig> config_;
};

}  // namespace occ::ff
