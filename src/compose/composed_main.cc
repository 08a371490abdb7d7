// occ_composed: chosen control stages in one process on one LCM instance (like ROS 2
// composable nodes), with the channels and outputs of the separate nodes.
//   --stages planar_control,feedforward,feedback,drivetrain (any subset)
//   in/out: each hosted stage's own channels, as its node binary has them (its flags
//           carry the stage's prefix: --ff-mode, --fb-input, --dt-setpoint-channel, ...)
//   out: OCC_HEALTH for every hosted stage under its name, and for the process (--name)
//   The stages' node objects are the nodes' own (feedback: feedback/feedback_node.h).
#include <poll.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <set>

#include "common/config.h"
#include "common/node.h"
#include "common/robot_config.h"
#include "drivetrain/drivetrain_node.h"
#include "feedback/feedback_config.h"
#include "feedback/feedback_node.h"
#include "feedforward/feedforward_config.h"
#include "feedforward/feedforward_node.h"
#include "planar_control/planar_node.h"

namespace {

struct Flags {
  std::string lcm_url;
  std::string name = "composed";
  std::vector<std::string> stages;
  int lcm_queue = occ::kControlQueue;
  std::string robot = "config/robot.yaml";
  std::string planar_config = "config/planar_control.yaml";
  bool teleop_sync_from_start = false;
  double teleop_sync_wait_s = -1.0;  // < 0: the config's
  std::string ff_config = "config/feedforward.yaml";
  std::string ff_mode;
  std::string ff_input = occ::channel::kWheelPlan, ff_output = occ::channel::kWheelFf;
  std::string fb_config = "config/feedback.yaml";
  std::string fb_calibration, fb_mode;
  std::string fb_input = occ::channel::kWheelFf, fb_output = occ::channel::kWheelFb;
  std::string dt_config = "config/drivetrain.yaml";
  std::string dt_calibration;
  std::string dt_setpoint_channel = occ::channel::kWheelFb;
  double dt_setpoint_sync_wait_s = -1.0;  // < 0: the config's
};

struct Hosted {
  std::unique_ptr<occ::planar::PlanarNode> planar;
  std::unique_ptr<occ::ff::FeedforwardNode> feedforward;
  std::unique_ptr<occ::feedback::FeedbackNode> feedback;
  std::unique_ptr<occ::drivetrain::DrivetrainNode> drivetrain;

  // (stage name, counters) of every hosted stage, in cascade order.
  std::vector<std::pair<std::string, const occ::HealthCounters*>> Counters() const {
    std::vector<std::pair<std::string, const occ::HealthCounters*>> out;
    if (planar) out.emplace_back("planar_control", &planar->counters());
    if (feedforward) out.emplace_back("feedforward", &feedforward->counters());
    if (feedback) out.emplace_back("feedback", &feedback->counters());
    if (drivetrain) out.emplace_back("drivetrain", &drivetrain->counters());
    return out;
  }
};

// Builds the chosen stages (configuration errors throw ConfigError here, at start-up).
Hosted Build(lcm::LCM& lcm, const Flags& f) {
  const std::set<std::string> chosen(f.stages.begin(), f.stages.end());
  const occ::RobotConfig robot = occ::LoadRobotConfig(f.robot);
  Hosted h;
  if (chosen.count("planar_control")) {
    occ::planar::PlanarConfig c = occ::planar::LoadPlanarConfig(f.planar_config, robot);
    if (f.teleop_sync_from_start) c.teleop_sync_from_start = true;
    if (f.teleop_sync_wait_s >= 0.0) c.teleop_sync_wait_s = f.teleop_sync_wait_s;
    h.planar = std::make_unique<occ::planar::PlanarNode>(lcm, c, f.lcm_queue);
  }
  if (chosen.count("feedforward")) {
    occ::ff::FeedforwardConfig c = occ::ff::LoadConfig(f.ff_config, robot);
    if (!f.ff_mode.empty()) c.mode = *occ::ff::ParseMode(f.ff_mode);
    h.feedforward =
        std::make_unique<occ::ff::FeedforwardNode>(lcm, c, f.ff_input, f.ff_output, f.lcm_queue);
  }
  if (chosen.count("feedback")) {
    occ::feedback::Config c = occ::feedback::LoadConfig(f.fb_config, robot);
    if (!f.fb_calibration.empty()) occ::feedback::ApplyCalibration(f.fb_calibration, &c);
    if (!f.fb_mode.empty()) {
      c.mode = f.fb_mode == "thesis" ? occ::feedback::Mode::kThesis : occ::feedback::Mode::kDefault;
    }
    h.feedback =
        std::make_unique<occ::feedback::FeedbackNode>(lcm, c, f.fb_input, f.fb_output, f.lcm_queue);
  }
  if (chosen.count("drivetrain")) {
    occ::drivetrain::DrivetrainConfig c = occ::drivetrain::LoadDrivetrainConfig(f.dt_config);
    if (f.dt_setpoint_sync_wait_s >= 0.0) c.setpoint_sync_wait_s = f.dt_setpoint_sync_wait_s;
    occ::drivetrain::DrivetrainModel model = occ::drivetrain::ModelFromRobot(robot);
    if (!f.dt_calibration.empty())
      model = occ::drivetrain::LoadCalibration(f.dt_calibration, model);
    h.drivetrain = std::make_unique<occ::drivetrain::DrivetrainNode>(
        lcm, c, model, f.dt_setpoint_channel, f.lcm_queue);
  }
  return h;
}

void PublishHealth(lcm::LCM& lcm, const Flags& f, const Hosted& h) {
  occ::HealthCounters all;
  all.ready = true;
  all.state = "running";
  for (const auto& [name, c] : h.Counters()) {
    const occ::health_t m = occ::ToLcm(name, *c, occ::WallUs());
    lcm.publish(occ::channel::kHealth, &m);
    all.ready = all.ready && c->ready;
    all.received += c->received;
    all.rejected += c->rejected;
    all.stale += c->stale;
    all.dropped += c->dropped;
    all.last_seq = std::max(all.last_seq, c->last_seq);
  }
  const occ::health_t m = occ::ToLcm(f.name, all, occ::WallUs());
  lcm.publish(occ::channel::kHealth, &m);
}

// As RunPlanarNode: one message per turn, the wall-clock deadlines of planar control and
// the drivetrain between.
int Loop(lcm::LCM& lcm, const Flags& f, const Hosted& h) {
  std::atomic<bool>& stop = occ::InstallStopSignals();
  constexpr int64_t kHealthPeriodUs = 100000;
  int64_t next_health_us = occ::MonotonicUs();
  while (!stop.load()) {
    const int64_t now = occ::MonotonicUs();
    if (h.planar) h.planar->OnWall(now);
    if (h.drivetrain) h.drivetrain->OnWall(now);
    if (now >= next_health_us) {
      PublishHealth(lcm, f, h);
      next_health_us = now + kHealthPeriodUs;
    }
    int64_t until = next_health_us;
    if (h.planar && h.planar->deadline_us() >= 0) until = std::min(until, h.planar->deadline_us());
    if (h.drivetrain && h.drivetrain->deadline_us() >= 0) {
      until = std::min(until, h.drivetrain->deadline_us());
    }
    const int wait_ms = static_cast<int>(std::max<int64_t>(0, (until - now + 999) / 1000));
    pollfd pfd{lcm.getFileno(), POLLIN, 0};
    if (poll(&pfd, 1, wait_ms) > 0) {
      if (lcm.handleTimeout(0) < 0) return 1;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "OCC composed stages: planar control, feedforward, feedback and the drivetrain manager "
      "(any subset) in one process on one LCM instance"};
  Flags f;
  app.add_option("--lcm-url", f.lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or loopback)");
  app.add_option("--name", f.name, "name of this process in OCC_HEALTH")->capture_default_str();
  app.add_option("--stages", f.stages, "stages to host, comma separated")
      ->required()
      ->delimiter(',')
      ->check(CLI::IsMember({"planar_control", "feedforward", "feedback", "drivetrain"}));
  app.add_option("--robot", f.robot, "robot config")->capture_default_str();
  app.add_option("--lcm-queue", f.lcm_queue,
                 "capacity of each hosted stage's input subscription queues (1: DESIGN.md §3; "
                 "a replay raises it: tools/replay.py)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  auto* planar = app.add_option_group("planar_control");
  planar->add_option("--planar-config", f.planar_config, "planar control config")
      ->capture_default_str();
  planar->add_flag("--teleop-sync-from-start", f.teleop_sync_from_start,
                   "wait for the tick-stamped teleop command from the first tick (lockstep)");
  planar
      ->add_option("--teleop-sync-wait-s", f.teleop_sync_wait_s,
                   "override the config's teleop_sync_wait_s")
      ->check(CLI::Range(0.0, 10.0));
  auto* ff = app.add_option_group("feedforward");
  ff->add_option("--ff-config", f.ff_config, "feedforward config")->capture_default_str();
  ff->add_option("--ff-mode", f.ff_mode, "override the config's mode")
      ->check(CLI::IsMember({"exact", "thesis-time", "thesis-travel"}));
  ff->add_option("--ff-input", f.ff_input, "plan channel")->capture_default_str();
  ff->add_option("--ff-output", f.ff_output, "set-point channel")->capture_default_str();
  auto* fb = app.add_option_group("feedback");
  fb->add_option("--fb-config", f.fb_config, "feedback config")->capture_default_str();
  fb->add_option("--fb-calibration", f.fb_calibration, "calibration file (feedback: section)");
  fb->add_option("--fb-mode", f.fb_mode, "override the config's mode")
      ->check(CLI::IsMember({"default", "thesis"}));
  fb->add_option("--fb-input", f.fb_input, "set-point input channel")->capture_default_str();
  fb->add_option("--fb-output", f.fb_output, "set-point output channel")->capture_default_str();
  auto* dt = app.add_option_group("drivetrain");
  dt->add_option("--dt-config", f.dt_config, "drivetrain config")->capture_default_str();
  dt->add_option("--dt-calibration", f.dt_calibration, "per-motor calibration YAML");
  dt->add_option("--dt-setpoint-channel", f.dt_setpoint_channel,
                 "channel of the final wheel set-points")
      ->capture_default_str();
  dt->add_option("--dt-setpoint-sync-wait-s", f.dt_setpoint_sync_wait_s,
                 "override the config's setpoint_sync_wait_s (lockstep)")
      ->check(CLI::Range(0.0, 10.0));
  CLI11_PARSE(app, argc, argv);

  lcm::LCM lcm(occ::ResolveLcmUrl(f.lcm_url));
  if (!lcm.good()) {
    spdlog::error("composed: cannot open LCM at {}", occ::ResolveLcmUrl(f.lcm_url));
    return 1;
  }
  Hosted hosted;
  try {
    hosted = Build(lcm, f);
  } catch (const std::exception& e) {  // ConfigError, ProfileError: start-up only
    spdlog::error("composed: {}", e.what());
    return 2;
  }
  std::string names;
  for (const auto& [name, c] : hosted.Counters()) names += (names.empty() ? "" : ", ") + name;
  spdlog::info("composed: {} in one process on {}", names, occ::ResolveLcmUrl(f.lcm_url));
  return Loop(lcm, f, hosted);
}
