// occ_feedback: front/rear torque-comparison feedback (see feedback_controller.h).
//   in:  OCC_WHEEL_STATE (torques, speeds; the tick clock)
//        --input set-points (default OCC_WHEEL_FF; OCC_WHEEL_PLAN without feedforward)
//   out: --output corrected set-points (default OCC_WHEEL_FB), same seq/utime as the input
//        OCC_FB_STATUS every tick; OCC_HEALTH at 10 Hz
//   Stale or non-finite wheel state: no correction, set-points pass through, counted.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "common/config.h"
#include "common/node.h"
#include "common/node_flags.h"
#include "feedback/feedback_config.h"
#include "feedback/feedback_node.h"

int main(int argc, char** argv) {
  CLI::App app{"OCC feedback: front/rear torque comparison"};
  std::string url, config_file = "config/feedback.yaml", robot_file = "config/robot.yaml";
  std::string calibration, input = occ::channel::kWheelFf, output = occ::channel::kWheelFb;
  std::string mode_override;
  int lcm_queue = occ::kControlQueue;
  app.add_option("--lcm-url", url, "LCM URL (default: $LCM_DEFAULT_URL or loopback udpm)");
  app.add_option("--config", config_file, "feedback config")->check(CLI::ExistingFile);
  app.add_option("--robot", robot_file, "robot file")->check(CLI::ExistingFile);
  app.add_option("--calibration", calibration, "calibration file with a feedback: section")
      ->check(CLI::ExistingFile);
  app.add_option("--input", input, "set-point input channel");
  app.add_option("--output", output, "set-point output channel");
  app.add_option("--mode", mode_override, "override the config's mode")
      ->check(CLI::IsMember({"default", "thesis"}));
  occ::AddLcmQueueFlag(app, &lcm_queue);
  CLI11_PARSE(app, argc, argv);

  occ::feedback::Config config;
  try {
    config = occ::feedback::LoadConfig(config_file, occ::LoadRobotConfig(robot_file));
    if (!calibration.empty()) occ::feedback::ApplyCalibration(calibration, &config);
  } catch (const occ::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  if (!mode_override.empty()) {
    config.mode =
        mode_override == "thesis" ? occ::feedback::Mode::kThesis : occ::feedback::Mode::kDefault;
  }
  lcm::LCM lcm(occ::ResolveLcmUrl(url));
  if (!lcm.good()) {
    spdlog::error("cannot open LCM at {}", occ::ResolveLcmUrl(url));
    return 1;
  }
  const occ::feedback::FeedbackNode node(lcm, config, input, output, lcm_queue);
  occ::RunOptions options;
  options.node_name = "feedback";
  return occ::RunNode(lcm, node.counters(), options);
}
