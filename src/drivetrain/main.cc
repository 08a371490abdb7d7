// occ_drivetrain: motor side <-> wheel side, the only place that knows gear and signs.
//   in:  OCC_MOTOR_STATE  motor_state_t  the tick: -> OCC_WHEEL_STATE, and the hold check
//   in:  OCC_WHEEL_FB     wheel_speeds_t final set-points (--setpoint-channel)
//   out: OCC_WHEEL_STATE  wheel_state_t  angle, rim speed, torque, positive = forward
//   out: OCC_MOTOR_CMD    motor_cmd_t    limited motor targets; zero while holding
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "common/config.h"
#include "common/node.h"
#include "common/node_flags.h"
#include "common/robot_config.h"
#include "drivetrain/drivetrain_node.h"

namespace {

struct Flags {
  std::string lcm_url;
  std::string config = "config/drivetrain.yaml";
  std::string robot = "config/robot.yaml";
  std::string calibration;
  std::string setpoint_channel = occ::channel::kWheelFb;
  int lcm_queue = occ::kControlQueue;
  double setpoint_sync_wait_s = -1.0;  // < 0: the config's
};

int Run(const Flags& flags) {
  const occ::RobotConfig robot = occ::LoadRobotConfig(flags.robot);
  occ::drivetrain::DrivetrainConfig config = occ::drivetrain::LoadDrivetrainConfig(flags.config);
  if (flags.setpoint_sync_wait_s >= 0.0) config.setpoint_sync_wait_s = flags.setpoint_sync_wait_s;
  occ::drivetrain::DrivetrainModel model = occ::drivetrain::ModelFromRobot(robot);
  if (!flags.calibration.empty()) {
    model = occ::drivetrain::LoadCalibration(flags.calibration, model);
  }
  for (int i = 0; i < occ::kNumWheels; ++i) {
    spdlog::info("drivetrain: motor {}: sign {:+.0f}, torque gain {:.4f} N m/A", i,
                 model.motors[i].sign, model.motors[i].torque_gain_nm_a);
  }
  lcm::LCM lcm(occ::ResolveLcmUrl(flags.lcm_url));
  if (!lcm.good()) {
    spdlog::error("drivetrain: cannot open LCM at {}", occ::ResolveLcmUrl(flags.lcm_url));
    return 1;
  }
  occ::drivetrain::DrivetrainNode node(lcm, config, model, flags.setpoint_channel, flags.lcm_queue);
  spdlog::info("drivetrain: set-points from {}, gear {}, hold after {} ms", flags.setpoint_channel,
               model.gear_ratio, 1e3 * config.setpoint_timeout_s);
  occ::RunOptions options;
  options.node_name = "drivetrain";
  options.on_wall = [&node](int64_t now_us) { node.OnWall(now_us); };
  options.deadline_us = [&node] { return node.deadline_us(); };
  return occ::RunNode(lcm, node.counters(), options);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"OCC drivetrain manager: motor state -> wheel state, set-points -> motor commands"};
  Flags flags;
  app.add_option("--lcm-url", flags.lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or loopback)");
  app.add_option("--config", flags.config, "drivetrain config")->capture_default_str();
  app.add_option("--robot", flags.robot, "robot config (gear, signs, k_t)")->capture_default_str();
  app.add_option("--calibration", flags.calibration,
                 "per-motor calibration YAML (sign, torque gain); see src/drivetrain/README.md");
  app.add_option("--setpoint-channel", flags.setpoint_channel,
                 "channel of the final wheel set-points (OCC_WHEEL_PLAN without ff/fb)")
      ->capture_default_str();
  occ::AddSyncWaitFlag(app, "--setpoint-sync-wait-s", "setpoint_sync_wait_s",
                       &flags.setpoint_sync_wait_s);
  occ::AddLcmQueueFlag(app, &flags.lcm_queue);
  CLI11_PARSE(app, argc, argv);
  try {
    return Run(flags);
  } catch (const occ::ConfigError& e) {
    spdlog::error("drivetrain: {}", e.what());
    return 2;
  }
}
