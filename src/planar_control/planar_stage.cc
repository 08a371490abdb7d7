#include "planar_control/planar_stage.h"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "common/node_flags.h"
#include "common/share.h"
#include "planar_control/planar_controller.h"
#include "planar_control/planar_node.h"

namespace occ::planar {

namespace {

class PlanarStage final : public Stage {
 public:
  std::string name() const override { return "planar_control"; }
  void AddFlags(CLI::App& app, const std::string& prefix) override {
    AddConfigFlag(app, prefix, &config_file_, "planar control config");
    app.add_flag("--" + prefix + "teleop-sync-from-start", sync_from_start_,
                 "wait for the teleop command that answers each tick from the first tick "
                 "(lockstep graphs)");
    AddSyncWaitFlag(app, "--" + prefix + "teleop-sync-wait-s", "teleop_sync_wait_s", &sync_wait_s_);
  }
  void Load(const RobotConfig& robot) override {
    PlanarConfig c = LoadPlanarConfig(config_file_, robot);
    if (sync_from_start_) c.teleop_sync_from_start = true;
    if (sync_wait_s_ >= 0.0) c.teleop_sync_wait_s = sync_wait_s_;
    config_ = c;
  }
  std::unique_ptr<StageNode> Make(lcm::LCM& lcm, int queue) const override {
    const PlanarConfig& c = config_.value();
    spdlog::info("planar_control: w_front {} m, w_rear {} m, teleop timeout {} s", c.w_front_m,
                 c.w_rear_m, c.teleop_timeout_s);
    return std::make_unique<PlanarNode>(lcm, c, queue);
  }

 private:
  std::string config_file_ = occ::ResolveShared("config/planar_control.yaml");
  bool sync_from_start_ = false;
  double sync_wait_s_ = -1.0;  // < 0: the config's
  std::optional<PlanarConfig> config_;
};

}  // namespace

std::unique_ptr<Stage> MakePlanarStage() { return std::make_unique<PlanarStage>(); }

}  // namespace occ::planar
