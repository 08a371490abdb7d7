#include "feedforward/feedforward_stage.h"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "feedforward/feedforward_config.h"
#include "feedforward/feedforward_node.h"

namespace occ::ff {

void FeedforwardStage::AddFlags(CLI::App& app, const std::string& prefix) {
  app.add_option("--" + prefix + "config", config_file_, "feedforward config")
      ->capture_default_str();
  app.add_option("--" + prefix + "mode", mode_, "override the config's mode")
      ->check(CLI::IsMember({"exact", "thesis-time", "thesis-travel"}));
  app.add_option("--" + prefix + "input", input_, "plan channel")->capture_default_str();
  app.add_option("--" + prefix + "output", output_, "set-point channel")->capture_default_str();
}

void FeedforwardStage::Load(const RobotConfig& robot) {
  FeedforwardConfig c = LoadConfig(config_file_, robot);
  if (!mode_.empty()) c.mode = *ParseMode(mode_);
  config_ = c;
}

std::unique_ptr<StageNode> FeedforwardStage::Make(lcm::LCM& lcm, int queue) const {
  const FeedforwardConfig& c = config_.value();
  spdlog::info("feedforward: mode {}, {} -> {}, cam gain {} 1/s, smoothing {} ms", ToString(c.mode),
               input_, output_, c.cam_gain_per_s, c.smoothing_s * 1e3);
  return std::make_unique<FeedforwardNode>(lcm, c, input_, output_, queue);
}

}  // namespace occ::ff
