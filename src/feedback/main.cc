// occ_feedback: front/rear torque-comparison feedback (see feedback_controller.h).
//   in:  OCC_WHEEL_STATE (torques, speeds; the tick clock)
//        --input set-points (default OCC_WHEEL_FF; OCC_WHEEL_PLAN without feedforward)
//   out: --output corrected set-points (default OCC_WHEEL_FB), same seq/utime as the input
//        OCC_FB_STATUS every tick; OCC_HEALTH at 10 Hz
//   Stale or non-finite wheel state: no correction, set-points pass through, counted.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <optional>

#include "common/config.h"
#include "common/node.h"
#include "common/tick_buffer.h"
#include "feedback/feedback_config.h"
#include "feedback/feedback_lcm.h"

int main(int argc, char** argv) {
  CLI::App app{"OCC feedback: front/rear torque comparison"};
  std::string url, config_file = "config/feedback.yaml", robot_file = "config/robot.yaml";
  std::string calibration, input = occ::channel::kWheelFf, output = occ::channel::kWheelFb;
  std::string mode_override;
  app.add_option("--lcm-url", url, "LCM URL (default: $LCM_DEFAULT_URL or loopback udpm)");
  app.add_option("--config", config_file, "feedback config")->check(CLI::ExistingFile);
  app.add_option("--robot", robot_file, "robot file")->check(CLI::ExistingFile);
  app.add_option("--calibration", calibration, "calibration file with a feedback: section")
      ->check(CLI::ExistingFile);
  app.add_option("--input", input, "set-point input channel");
  app.add_option("--output", output, "set-point output channel");
  app.add_option("--mode", mode_override, "override the config's mode")
      ->check(CLI::IsMember({"default", "thesis"}));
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
  occ::feedback::FeedbackController controller(config);
  occ::HealthCounters health;
  occ::Throttle reject_log, stale_log;

  // Wheel states wait here until the set-points of their tick arrive, and set-points
  // that overtake their tick's wheel state wait for it (until the next set-points), so
  // the output does not depend on arrival timing (common/tick_buffer.h).
  occ::TickBuffer<occ::wheel_state_t> states;
  int64_t newest_state_seq = -1;
  std::optional<occ::wheel_speeds_t> pending;
  const auto feed = [&](const occ::wheel_state_t& m) {
    if (controller.OnWheelState(occ::feedback::FromLcm(m))) return;
    ++health.rejected;
    int64_t n = 0;
    if (reject_log.Allow(&n)) {
      spdlog::warn("rejected wheel state seq {}: non-finite torque or speed ({} more)", m.seq, n);
    }
  };
  const auto process = [&](const occ::wheel_speeds_t& m) {
    const int64_t t0 = occ::MonotonicUs();
    states.TakeUpTo(m.seq, feed);
    occ::feedback::Status status;
    const occ::feedback::Speeds in = occ::feedback::FromLcm(m);
    const occ::wheel_speeds_t out = occ::feedback::ToLcm(controller.Step(in, &status));
    lcm.publish(output, &out);
    const occ::feedback_status_t st = occ::feedback::ToLcm(status, in, config.mode);
    lcm.publish(occ::channel::kFbStatus, &st);
    if (status.reason == "stale" || status.reason == "non-finite") {
      ++health.stale;
      int64_t n = 0;
      if (stale_log.Allow(&n)) {
        spdlog::warn("seq {}: {} input, set-points passed through ({} more)", m.seq, status.reason,
                     n);
      }
    }
    health.last_seq = m.seq;
    health.RecordStep(static_cast<double>(occ::MonotonicUs() - t0));
  };
  const auto release_pending = [&] {
    if (!pending) return;
    const occ::wheel_speeds_t m = *pending;
    pending.reset();
    process(m);
  };
  occ::Subscribe<occ::wheel_state_t>(lcm, occ::channel::kWheelState, occ::kControlQueue,
                                     [&](const occ::wheel_state_t& m) {
                                       ++health.received;
                                       if (!states.Push(m.seq, m)) {
                                         ++health.dropped;
                                         return;
                                       }
                                       newest_state_seq = m.seq;
                                       if (pending && m.seq >= pending->seq) release_pending();
                                     });
  occ::Subscribe<occ::wheel_speeds_t>(lcm, input, occ::kControlQueue,
                                      [&](const occ::wheel_speeds_t& m) {
                                        ++health.received;
                                        release_pending();
                                        if (newest_state_seq < m.seq) {
                                          pending = m;
                                          return;
                                        }
                                        process(m);
                                      });
  health.ready = true;
  health.state = "running";
  occ::RunOptions options;
  options.node_name = "feedback";
  return occ::RunNode(lcm, health, options);
}
