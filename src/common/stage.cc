#include "common/stage.h"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "common/config.h"
#include "common/node_flags.h"
#include "common/share.h"

namespace occ {

namespace {

int Serve(lcm::LCM& lcm, const std::string& process_name,
          const std::vector<std::pair<std::string, StageNode*>>& nodes, bool one_stage) {
  RunOptions options;
  options.node_name = process_name;
  options.on_wall = [&nodes](int64_t now_us) {
    for (const auto& [name, node] : nodes) node->OnWall(now_us);
  };
  options.deadline_us = [&nodes] {
    int64_t until = -1;
    for (const auto& [name, node] : nodes) {
      const int64_t d = node->deadline_us();
      if (d >= 0 && (until < 0 || d < until)) until = d;
    }
    return until;
  };
  if (one_stage) return RunNode(lcm, nodes.front().second->counters(), options);
  options.publish_health = [&] {
    HealthCounters all;
    all.ready = true;
    all.state = "running";
    for (const auto& [name, node] : nodes) {
      const HealthCounters& c = node->counters();
      const health_t m = ToLcm(name, c, WallUs());
      lcm.publish(channel::kHealth, &m);
      all.ready = all.ready && c.ready;
      all.received += c.received;
      all.rejected += c.rejected;
      all.stale += c.stale;
      all.dropped += c.dropped;
      all.last_seq = std::max(all.last_seq, c.last_seq);
    }
    const health_t m = ToLcm(process_name, all, WallUs());
    lcm.publish(channel::kHealth, &m);
  };
  const HealthCounters unused;  // publish_health sums the stages' own
  return RunNode(lcm, unused, options);
}

}  // namespace

int RunStages(lcm::LCM& lcm, const std::string& process_name,
              const std::vector<std::pair<std::string, StageNode*>>& nodes) {
  return Serve(lcm, process_name, nodes, false);
}

int RunStageMain(Stage& stage, const std::string& about, int argc, char** argv) {
  CLI::App app{about};
  std::string lcm_url, robot_file = occ::ResolveShared("config/robot.yaml");
  int queue = kControlQueue;
  bool check = false;
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or loopback)");
  app.add_option("--robot", robot_file, "robot config")->capture_default_str();
  AddLcmQueueFlag(app, &queue);
  AddCheckFlag(app, &check);
  stage.AddFlags(app, "");
  CLI11_PARSE(app, argc, argv);
  const std::string name = stage.name();
  try {
    stage.Load(LoadRobotConfig(robot_file));
  } catch (const std::exception& e) {  // ConfigError, ProfileError: start-up only
    spdlog::error("{}: {}", name, e.what());
    return 2;
  }
  if (check) {
    ReportCheckPassed(name);
    return 0;
  }
  lcm::LCM lcm(ResolveLcmUrl(lcm_url));
  if (!lcm.good()) {
    spdlog::error("{}: cannot open LCM at {}", name, ResolveLcmUrl(lcm_url));
    return 1;
  }
  const std::unique_ptr<StageNode> node = stage.Make(lcm, queue);
  return Serve(lcm, name, {{name, node.get()}}, true);
}

}  // namespace occ
