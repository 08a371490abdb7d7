#include "planar_control/planar_stage.h"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "common/node_flags.h"
#include "planar_control/planar_node.h"

namespace occ::planar {

void PlanarStage::AddFlags(CLI::App& app, const std::string& prefix) {
  app.add_option("--" + prefix + "config", config_file_, "planar control config")
      ->capture_default_str();
  app.add_flag("--" + prefix + "teleop-sync-from-start", sync_from_start_,
               "wait for the teleop command that answers each tick from the first tick "
               "(lockstep graphs)");
  AddSyncWaitFlag(app, "--" + prefix + "teleop-sync-wait-s", "teleop_sync_wait_s", &sync_wait_s_);
}

void PlanarStage::Load(const RobotConfig& robot) {
  PlanarConfig c = LoadPlanarConfig(config_file_, robot);
  if (sync_from_start_) c.teleop_sync_from_start = true;
  if (sync_wait_s_ >= 0.0) c.teleop_sync_wait_s = sync_wait_s_;
  config_ = c;
}

std::unique_ptr<StageNode> PlanarStage::Make(lcm::LCM& lcm, int queue) const {
  const PlanarConfig& c = config_.value();
  spdlog::info("planar_control: w_front {} m, w_rear {} m, teleop timeout {} s", c.w_front_m,
               c.w_rear_m, c.teleop_timeout_s);
  return std::make_unique<PlanarNode>(lcm, c, queue);
}

}  // namespace occ::planar
