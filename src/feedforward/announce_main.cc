// occ_announce (./occ announce): an operator's obstacle announcement, as on the thesis'
// robot, where the operator started the feedforward by announcing each edge by eye.
//
//   flags --> the feedforward's own check (FeedforwardController::Announce) --> OCC_OBSTACLE
//         <-- OCC_FF_STATUS: the crossing is active (the feedforward took it)
//
// It refuses an announcement the feedforward would refuse, with its reason (exit 2), so an
// operator learns at once that "concave 200" is not an edge. Published with source
// "operator" and tick_seq -1 (tied to no tick: the feedforward takes it at its next plan).
#include <poll.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "common/config.h"
#include "common/node.h"
#include "common/robot_config.h"
#include "feedforward/feedforward_config.h"
#include "feedforward/feedforward_controller.h"
#include "occ/feedforward_status_t.hpp"
#include "occ/obstacle_t.hpp"

namespace {

struct Flags {
  std::string kind;
  double gamma_deg = 0.0;
  double size_m = 0.0;
  std::string spec;
  double distance_m = 0.05;
  int direction = 1;
  std::string source = "operator";
  std::string robot = "config/robot.yaml";
  std::string feedforward_config = "config/feedforward.yaml";
  std::string mode;  // the feedforward's --mode, if the graph gives one
  std::string lcm_url;
  double wait_s = 1.0;
};

occ::ff::Obstacle ObstacleOf(const Flags& f) {
  occ::ff::Obstacle o;
  o.source = f.source;
  o.kind = f.kind;
  o.gamma_deg = f.gamma_deg;
  o.size_m = f.size_m;
  o.spec = f.spec;
  o.distance_m = f.distance_m;
  o.direction = f.direction;
  return o;
}

occ::obstacle_t ToMessage(const occ::ff::Obstacle& o) {
  occ::obstacle_t m{};
  m.utime = occ::WallUs();
  m.seq = 0;
  m.tick_seq = -1;
  m.source = o.source;
  m.kind = o.kind;
  m.gamma_deg = o.gamma_deg;
  m.size_m = o.size_m;
  m.spec = o.spec;
  m.distance_m = o.distance_m;
  m.direction = static_cast<int8_t>(o.direction);
  return m;
}

// Waits up to `wait_s` for a feedforward status that reports a crossing; true if one came.
bool WaitForCrossing(lcm::LCM& lcm, double wait_s) {
  bool active = false;
  lcm::Subscription* sub = occ::Subscribe<occ::feedforward_status_t>(
      lcm, occ::channel::kFfStatus, 100,
      [&active](const occ::feedforward_status_t& s) { active = active || s.active; });
  const int64_t deadline = occ::MonotonicUs() + static_cast<int64_t>(wait_s * 1e6);
  while (!active && occ::MonotonicUs() < deadline) {
    pollfd fd{lcm.getFileno(), POLLIN, 0};
    const int64_t left_ms = (deadline - occ::MonotonicUs()) / 1000;
    if (::poll(&fd, 1, static_cast<int>(std::max<int64_t>(left_ms, 1))) > 0) lcm.handle();
  }
  lcm.unsubscribe(sub);
  return active;
}

}  // namespace

int main(int argc, char** argv) {
  Flags f;
  CLI::App app{
      "occ_announce: announce an obstacle to the feedforward (OCC_OBSTACLE, source operator), "
      "checked by the feedforward's own rules first"};
  app.add_option("--kind", f.kind, "concave | convex | iprofile | step | spec")
      ->required()
      ->check(CLI::IsMember({"concave", "convex", "iprofile", "step", "spec"}));
  app.add_option("--gamma-deg", f.gamma_deg,
                 "interior angle: [90, 180) concave, (180, 270] convex");
  app.add_option("--size-m", f.size_m, "I-profile thickness or step height [m]");
  app.add_option("--spec", f.spec, "profile SPEC (kinematics syntax) for --kind spec");
  app.add_option("--distance-m", f.distance_m,
                 "leading wheel travel until the edge begins (what the operator sees)")
      ->capture_default_str();
  app.add_option("--direction", f.direction, "+1 driving forward, -1 backward")
      ->capture_default_str()
      ->check(CLI::IsMember({-1, 1}));
  app.add_option("--source", f.source, "who announces")->capture_default_str();
  app.add_option("--robot", f.robot, "robot file")->capture_default_str();
  app.add_option("--feedforward-config", f.feedforward_config,
                 "the feedforward's config, whose rules the announcement must pass")
      ->capture_default_str();
  app.add_option("--mode", f.mode, "the feedforward's mode, if its graph overrides the config's")
      ->check(CLI::IsMember({"exact", "thesis-time", "thesis-travel"}));
  app.add_option("--lcm-url", f.lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or loopback)");
  app.add_option("--wait-s", f.wait_s,
                 "wait this long for the feedforward to report the crossing (0: do not wait)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const occ::ff::Obstacle obstacle = ObstacleOf(f);
  try {
    occ::ff::FeedforwardConfig config =
        occ::ff::LoadConfig(f.feedforward_config, occ::LoadRobotConfig(f.robot));
    if (!f.mode.empty()) config.mode = *occ::ff::ParseMode(f.mode);
    occ::ff::FeedforwardController check(config);
    const std::string why = check.Announce(obstacle);
    if (!why.empty()) {
      spdlog::error("announcement refused (as the feedforward would): {}", why);
      return 2;
    }
  } catch (const occ::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  lcm::LCM lcm(occ::ResolveLcmUrl(f.lcm_url));
  if (!lcm.good()) {
    spdlog::error("LCM initialisation failed ({})", occ::ResolveLcmUrl(f.lcm_url));
    return 1;
  }
  const occ::obstacle_t msg = ToMessage(obstacle);
  lcm.publish(occ::channel::kObstacle, &msg);
  spdlog::info("announced {} gamma {} deg, size {} m, {} m ahead, direction {:+d}", msg.kind,
               msg.gamma_deg, msg.size_m, msg.distance_m, f.direction);
  if (f.wait_s <= 0.0) return 0;
  if (WaitForCrossing(lcm, f.wait_s)) {
    spdlog::info("the feedforward reports the crossing active");
    return 0;
  }
  spdlog::error("no feedforward reported a crossing within {} s (is the graph running, on {}?)",
                f.wait_s, occ::ResolveLcmUrl(f.lcm_url));
  return 1;
}
