#include "feedback/feedback_stage.h"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "feedback/feedback_config.h"
#include "feedback/feedback_node.h"

namespace occ::feedback {

void FeedbackStage::AddFlags(CLI::App& app, const std::string& prefix) {
  app.add_option("--" + prefix + "config", config_file_, "feedback config")->capture_default_str();
  app.add_option("--" + prefix + "calibration", calibration_,
                 "calibration file with a feedback: section");
  app.add_option("--" + prefix + "mode", mode_, "override the config's mode")
      ->check(CLI::IsMember({"default", "thesis"}));
  app.add_option("--" + prefix + "input", input_, "set-point input channel")->capture_default_str();
  app.add_option("--" + prefix + "output", output_, "set-point output channel")
      ->capture_default_str();
}

void FeedbackStage::Load(const RobotConfig& robot) {
  Config c = LoadConfig(config_file_, robot);
  if (!calibration_.empty()) ApplyCalibration(calibration_, &c);
  if (!mode_.empty()) c.mode = mode_ == "thesis" ? Mode::kThesis : Mode::kDefault;
  config_ = c;
}

std::unique_ptr<StageNode> FeedbackStage::Make(lcm::LCM& lcm, int queue) const {
  const Config& c = config_.value();
  spdlog::info("feedback: mode {}, {} -> {}", c.mode == Mode::kThesis ? "thesis" : "default",
               input_, output_);
  return std::make_unique<FeedbackNode>(lcm, c, input_, output_, queue);
}

}  // namespace occ::feedback
