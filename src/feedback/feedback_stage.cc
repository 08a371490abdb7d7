#include "feedback/feedback_stage.h"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "common/node.h"
#include "common/node_flags.h"
#include "common/share.h"
#include "feedback/feedback_config.h"
#include "feedback/feedback_controller.h"
#include "feedback/feedback_node.h"

namespace occ::feedback {

namespace {

class FeedbackStage final : public Stage {
 public:
  std::string name() const override { return "feedback"; }
  void AddFlags(CLI::App& app, const std::string& prefix) override {
    AddConfigFlag(app, prefix, &config_file_, "feedback config");
    app.add_option("--" + prefix + "calibration", calibration_,
                   "calibration file with a feedback: section");
    app.add_option("--" + prefix + "mode", mode_, "override the config's mode")
        ->check(CLI::IsMember({"default", "thesis"}));
    app.add_option("--" + prefix + "input", input_, "set-point input channel")
        ->capture_default_str();
    app.add_option("--" + prefix + "output", output_, "set-point output channel")
        ->capture_default_str();
  }
  void Load(const RobotConfig& robot) override {
    Config c = LoadConfig(config_file_, robot);
    if (!calibration_.empty()) ApplyCalibration(calibration_, &c);
    if (!mode_.empty()) c.mode = mode_ == "thesis" ? Mode::kThesis : Mode::kDefault;
    config_ = c;
  }
  std::unique_ptr<StageNode> Make(lcm::LCM& lcm, int queue) const override {
    const Config& c = config_.value();
    spdlog::info("feedback: mode {}, {} -> {}", c.mode == Mode::kThesis ? "thesis" : "default",
                 input_, output_);
    return std::make_unique<FeedbackNode>(lcm, c, input_, output_, queue);
  }

 private:
  std::string config_file_ = occ::ResolveShared("config/feedback.yaml");
  std::string calibration_;  // "": none
  std::string mode_;         // "": the config's
  std::string input_ = channel::kWheelFf;
  std::string output_ = channel::kWheelFb;
  std::optional<Config> config_;
};

}  // namespace

std::unique_ptr<Stage> MakeFeedbackStage() { return std::make_unique<FeedbackStage>(); }

}  // namespace occ::feedback
