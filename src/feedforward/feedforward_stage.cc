#include "feedforward/feedforward_stage.h"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "common/node.h"
#include "common/node_flags.h"
#include "common/share.h"
#include "feedforward/feedforward_config.h"
#include "feedforward/feedforward_controller.h"
#include "feedforward/feedforward_node.h"

namespace occ::ff {

namespace {

class FeedforwardStage final : public Stage {
 public:
  std::string name() const override { return "feedforward"; }
  void AddFlags(CLI::App& app, const std::string& prefix) override {
    AddConfigFlag(app, prefix, &config_file_, "feedforward config");
    app.add_option("--" + prefix + "mode", mode_, "override the config's mode")
        ->check(CLI::IsMember({"exact", "thesis-time", "thesis-travel"}));
    app.add_option("--" + prefix + "input", input_, "plan channel")->capture_default_str();
    app.add_option("--" + prefix + "output", output_, "set-point channel")->capture_default_str();
  }
  void Load(const RobotConfig& robot) override {
    FeedforwardConfig c = LoadConfig(config_file_, robot);
    if (!mode_.empty()) c.mode = *ParseMode(mode_);
    config_ = c;
  }
  std::unique_ptr<StageNode> Make(lcm::LCM& lcm, int queue) const override {
    const FeedforwardConfig& c = config_.value();
    spdlog::info("feedforward: mode {}, {} -> {}, cam gain {} 1/s, smoothing {} ms",
                 ToString(c.mode), input_, output_, c.cam_gain_per_s, c.smoothing_s * 1e3);
    return std::make_unique<FeedforwardNode>(lcm, c, input_, output_, queue);
  }

 private:
  std::string config_file_ = occ::ResolveShared("config/feedforward.yaml");
  std::string mode_;  // "": the config's
  std::string input_ = channel::kWheelPlan;
  std::string output_ = channel::kWheelFf;
  std::optional<FeedforwardConfig> config_;
};

}  // namespace

std::unique_ptr<Stage> MakeFeedforwardStage() { return std::make_unique<FeedforwardStage>(); }

}  // namespace occ::ff
