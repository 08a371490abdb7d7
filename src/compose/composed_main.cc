// occ_composed: chosen control stages in one process on one LCM instance (like ROS 2
// composable nodes), with the channels and outputs of the separate nodes.
//   --stages planar_control,feedforward,feedback,drivetrain (any subset)
//   in/out: each hosted stage's own channels, as its node binary has them (its flags
//           carry the stage's prefix: --ff-mode, --fb-input, --dt-setpoint-channel, ...)
//   out: OCC_HEALTH for every hosted stage under its name, and for the process (--name)
//   The stages' node objects are the nodes' own (feedback: feedback/feedback_node.h).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <set>

#include "common/config.h"
#include "common/node.h"
#include "common/node_flags.h"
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

// The hosted stages' wall-clock deadlines (planar control's, the drivetrain's), the
// earliest first; < 0: none.
int64_t EarliestDeadline(const Hosted& h) {
  int64_t until = -1;
  for (const int64_t d :
       {h.planar ? h.planar->deadline_us() : -1, h.drivetrain ? h.drivetrain->deadline_us() : -1}) {
    if (d >= 0 && (until < 0 || d < until)) until = d;
  }
  return until;
}

int Loop(lcm::LCM& lcm, const Flags& f, const Hosted& h) {
  occ::RunOptions options;
  options.node_name = f.name;
  options.on_wall = [&h](int64_t now_us) {
    if (h.planar) h.planar->OnWall(now_us);
    if (h.drivetrain) h.drivetrain->OnWall(now_us);
  };
  options.deadline_us = [&h] { return EarliestDeadline(h); };
  options.publish_health = [&] { PublishHealth(lcm, f, h); };
  const occ::HealthCounters unused;  // publish_health sums the stages' own
  return occ::RunNode(lcm, unused, options);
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
  occ::AddLcmQueueFlag(app, &f.lcm_queue);
  auto* planar = app.add_option_group("planar_control");
  planar->add_option("--planar-config", f.planar_config, "planar control config")
      ->capture_default_str();
  planar->add_flag("--teleop-sync-from-start", f.teleop_sync_from_start,
                   "wait for the tick-stamped teleop command from the first tick (lockstep)");
  occ::AddSyncWaitFlag(*planar, "--teleop-sync-wait-s", "teleop_sync_wait_s",
                       &f.teleop_sync_wait_s);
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
  occ::AddSyncWaitFlag(*dt, "--dt-setpoint-sync-wait-s", "setpoint_sync_wait_s",
                       &f.dt_setpoint_sync_wait_s);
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
