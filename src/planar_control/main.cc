// occ_planar_control: operator command -> four wheel speed set-points (thesis §4.2.3).
//   in:  OCC_TELEOP       teleop_t       latest operator command (v, omega, deadman)
//   in:  OCC_WHEEL_STATE  wheel_state_t  the tick clock: one plan per tick
//   out: OCC_WHEEL_PLAN   wheel_speeds_t rim speeds v -/+ omega*w, seq/utime of the tick
//   out: OCC_HEALTH       health_t       10 Hz; rejected = bad commands, stale = stale ticks
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "common/config.h"
#include "common/node.h"
#include "common/node_flags.h"
#include "common/robot_config.h"
#include "planar_control/planar_node.h"

namespace {

struct Flags {
  std::string lcm_url;
  std::string config = "config/planar_control.yaml";
  std::string robot = "config/robot.yaml";
  bool teleop_sync_from_start = false;
  double teleop_sync_wait_s = -1.0;  // < 0: the config's
  int lcm_queue = occ::kControlQueue;
};

int Run(const Flags& flags) {
  const occ::RobotConfig robot = occ::LoadRobotConfig(flags.robot);
  occ::planar::PlanarConfig config = occ::planar::LoadPlanarConfig(flags.config, robot);
  if (flags.teleop_sync_from_start) config.teleop_sync_from_start = true;
  if (flags.teleop_sync_wait_s >= 0.0) config.teleop_sync_wait_s = flags.teleop_sync_wait_s;
  lcm::LCM lcm(occ::ResolveLcmUrl(flags.lcm_url));
  if (!lcm.good()) {
    spdlog::error("planar_control: cannot open LCM at {}", occ::ResolveLcmUrl(flags.lcm_url));
    return 1;
  }
  occ::planar::PlanarNode node(lcm, config, flags.lcm_queue);
  spdlog::info("planar_control: running (w_front {} m, w_rear {} m, teleop timeout {} s)",
               config.w_front_m, config.w_rear_m, config.teleop_timeout_s);
  occ::RunOptions options;
  options.node_name = "planar_control";
  options.on_wall = [&node](int64_t now_us) { node.OnWall(now_us); };
  options.deadline_us = [&node] { return node.deadline_us(); };
  return occ::RunNode(lcm, node.counters(), options);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"OCC planar control: (v, omega) from teleop -> four wheel speeds per tick"};
  Flags flags;
  app.add_option("--lcm-url", flags.lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or loopback)");
  app.add_option("--config", flags.config, "planar control config")->capture_default_str();
  app.add_option("--robot", flags.robot, "robot config (geometry)")->capture_default_str();
  app.add_flag("--teleop-sync-from-start", flags.teleop_sync_from_start,
               "wait for the tick-stamped teleop command from the first tick (lockstep graphs)");
  occ::AddSyncWaitFlag(app, "--teleop-sync-wait-s", "teleop_sync_wait_s",
                       &flags.teleop_sync_wait_s);
  occ::AddLcmQueueFlag(app, &flags.lcm_queue);
  CLI11_PARSE(app, argc, argv);
  try {
    return Run(flags);
  } catch (const occ::ConfigError& e) {
    spdlog::error("planar_control: {}", e.what());
    return 2;
  }
}
