// Feedback as a stage (common/stage.h): its flags, files and node.
#pragma once

#include <optional>
#include <string>

#include "common/node.h"
#include "common/stage.h"
#include "feedback/feedback_controller.h"

namespace occ::feedback {

class FeedbackStage : public Stage {
 public:
  std::string name() const override { return "feedback"; }
  // --<prefix>config, --<prefix>calibration, --<prefix>mode, --<prefix>input,
  // --<prefix>output.
  void AddFlags(CLI::App& app, const std::string& prefix) override;
  void Load(const RobotConfig& robot) override;
  std::unique_ptr<StageNode> Make(lcm::LCM& lcm, int queue) const override;

 private:
  std::string config_file_ = "config/feedback.yaml";
  std::string calibration_;  // "": none
  std::string mode_;         // "": the config's
  std::string input_ = channel::kWheelFf;
  std::string output_ = channel::kWheelFb;
  std::optional<Config> config_;
};

}  // namespace occ::feedback
