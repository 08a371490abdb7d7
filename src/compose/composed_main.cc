// occ_composed: chosen control stages in one process on one LCM instance (like ROS 2
// composable nodes), with the channels and outputs of the separate nodes.
//   --stages planar_control,feedforward,feedback,drivetrain (any subset)
//   in/out: each hosted stage's own channels, as its node binary has them: the flags are
//           the stages' own (common/stage.h) under a prefix (--planar-config, --ff-mode,
//           --fb-input, --dt-setpoint-channel, ...)
//   out: OCC_HEALTH for every hosted stage under its name, and for the process (--name)
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <set>

#include "common/config.h"
#include "common/node.h"
#include "common/node_flags.h"
#include "common/robot_config.h"
#include "common/share.h"
#include "common/stage.h"
#include "drivetrain/drivetrain_stage.h"
#include "feedback/feedback_stage.h"
#include "feedforward/feedforward_stage.h"
#include "planar_control/planar_stage.h"

namespace {

struct Hosted {
  std::unique_ptr<occ::Stage> stage;
  const char* prefix;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "OCC composed stages: planar control, feedforward, feedback and the drivetrain manager "
      "(any subset) in one process on one LCM instance"};
  std::string lcm_url, name = "composed", robot_file = occ::ResolveShared("config/robot.yaml");
  std::vector<std::string> chosen;
  int queue = occ::kControlQueue;
  bool check = false;
  std::vector<Hosted> all;  // in cascade order
  all.push_back({occ::planar::MakePlanarStage(), "planar-"});
  all.push_back({occ::ff::MakeFeedforwardStage(), "ff-"});
  all.push_back({occ::feedback::MakeFeedbackStage(), "fb-"});
  all.push_back({occ::drivetrain::MakeDrivetrainStage(), "dt-"});
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or loopback)");
  app.add_option("--name", name, "name of this process in OCC_HEALTH")->capture_default_str();
  app.add_option("--stages", chosen, "stages to host, comma separated")
      ->required()
      ->delimiter(',')
      ->check(CLI::IsMember({"planar_control", "feedforward", "feedback", "drivetrain"}));
  app.add_option("--robot", robot_file, "robot config")->capture_default_str();
  occ::AddLcmQueueFlag(app, &queue);
  occ::AddCheckFlag(app, &check);
  for (const Hosted& h : all) h.stage->AddFlags(*app.add_option_group(h.stage->name()), h.prefix);
  CLI11_PARSE(app, argc, argv);

  const std::set<std::string> wanted(chosen.begin(), chosen.end());
  try {  // configuration errors, at start-up only
    const occ::RobotConfig robot = occ::LoadRobotConfig(robot_file);
    for (const Hosted& h : all) {
      if (wanted.count(h.stage->name())) h.stage->Load(robot);
    }
  } catch (const std::exception& e) {
    spdlog::error("composed: {}", e.what());
    return 2;
  }
  if (check) {
    occ::ReportCheckPassed(name);
    return 0;
  }
  lcm::LCM lcm(occ::ResolveLcmUrl(lcm_url));
  if (!lcm.good()) {
    spdlog::error("composed: cannot open LCM at {}", occ::ResolveLcmUrl(lcm_url));
    return 1;
  }
  std::vector<std::unique_ptr<occ::StageNode>> nodes;
  std::vector<std::pair<std::string, occ::StageNode*>> hosted;
  std::string names;
  for (const Hosted& h : all) {  // in cascade order
    if (!wanted.count(h.stage->name())) continue;
    nodes.push_back(h.stage->Make(lcm, queue));
    hosted.emplace_back(h.stage->name(), nodes.back().get());
    names += (names.empty() ? "" : ", ") + h.stage->name();
  }
  spdlog::info("composed: {} in one process on {}", names, occ::ResolveLcmUrl(lcm_url));
  return occ::RunStages(lcm, name, hosted);
}
