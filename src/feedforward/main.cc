// occ_feedforward: obstacle-aware wheel speed set-points (thesis ch. 3, docs/DESIGN.md §2).
//   in:  --input (OCC_WHEEL_PLAN) wheel_speeds_t  the plan; one output per plan
//   in:  OCC_WHEEL_STATE wheel_state_t  encoder angles: the leading pair's travel
//   in:  OCC_OBSTACLE    obstacle_t     announcements (kind, gamma, size/spec, distance)
//   out: --output (OCC_WHEEL_FF) wheel_speeds_t, OCC_FF_STATUS feedforward_status_t,
//        OCC_HEALTH health_t (rejected = bad announcements/plans/state, stale = old state)
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "common/config.h"
#include "common/node.h"
#include "common/node_flags.h"
#include "common/robot_config.h"
#include "feedforward/feedforward_config.h"
#include "feedforward/feedforward_node.h"

namespace {

struct Flags {
  std::string lcm_url;
  std::string config = "config/feedforward.yaml";
  std::string robot = "config/robot.yaml";
  std::string mode;
  std::string input = occ::channel::kWheelPlan;
  std::string output = occ::channel::kWheelFf;
  int lcm_queue = occ::kControlQueue;
};

int Run(const Flags& flags) {
  const occ::RobotConfig robot = occ::LoadRobotConfig(flags.robot);
  occ::ff::FeedforwardConfig config = occ::ff::LoadConfig(flags.config, robot);
  if (!flags.mode.empty()) config.mode = *occ::ff::ParseMode(flags.mode);
  lcm::LCM lcm(occ::ResolveLcmUrl(flags.lcm_url));
  if (!lcm.good()) {
    spdlog::error("feedforward: cannot open LCM at {}", occ::ResolveLcmUrl(flags.lcm_url));
    return 1;
  }
  occ::ff::FeedforwardNode node(lcm, config, flags.input, flags.output, flags.lcm_queue);
  spdlog::info("feedforward: mode {}, {} -> {}, cam gain {} 1/s, smoothing {} ms",
               occ::ff::ToString(config.mode), flags.input, flags.output, config.cam_gain_per_s,
               config.smoothing_s * 1e3);
  occ::RunOptions options;
  options.node_name = "feedforward";
  return occ::RunNode(lcm, node.counters(), options);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"OCC feedforward: plan + encoders + obstacle announcements -> wheel set-points"};
  Flags flags;
  app.add_option("--lcm-url", flags.lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or loopback)");
  app.add_option("--config", flags.config, "feedforward config")->capture_default_str();
  app.add_option("--robot", flags.robot, "robot config (geometry)")->capture_default_str();
  app.add_option("--mode", flags.mode, "override the config's mode")
      ->check(CLI::IsMember({"exact", "thesis-time", "thesis-travel"}));
  app.add_option("--input", flags.input, "plan channel")->capture_default_str();
  app.add_option("--output", flags.output, "set-point channel")->capture_default_str();
  occ::AddLcmQueueFlag(app, &flags.lcm_queue);
  CLI11_PARSE(app, argc, argv);
  try {
    return Run(flags);
  } catch (const occ::ConfigError& e) {
    spdlog::error("feedforward: {}", e.what());
    return 2;
  }
}
