// occ_sim: the physics simulator behind the motor bridge's LCM interface.
//
//   in:  OCC_MOTOR_CMD (motor speed targets, seq of the tick they answer)
//   out: OCC_MOTOR_STATE (exactly as the bridge), OCC_SIM_TRUTH (ground truth),
//        OCC_OBSTACLE (the track's announcements), OCC_HEALTH
//   --mode lockstep: advance when the command for the last tick arrives; realtime: wall clock.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>

#include "common/config.h"
#include "common/node.h"
#include "common/node_flags.h"
#include "common/share.h"
#include "sim/node/sim_node.h"

namespace {

// A simulator must never be able to command a real robot: outside a private network
// namespace it runs only on memq:// or when forced (--allow-shared-network, or
// OCC_ALLOW_SHARED_NETWORK=1 from occ_launch --allow-shared-network). True if refused.
bool RefusedOnSharedNetwork(const std::string& url, bool allow_shared) {
  const char* forced = std::getenv("OCC_ALLOW_SHARED_NETWORK");
  if (allow_shared || (forced != nullptr && std::string(forced) == "1")) return false;
  if (url.rfind("memq://", 0) == 0 || occ::InPrivateNetwork()) return false;
  spdlog::error(
      "occ_sim: refusing to run on a shared network (LCM URL {}): a simulation must never be "
      "able to command a real robot. Run it in a private network namespace (occ_launch does), "
      "on memq://, or pass --allow-shared-network if you mean it.",
      url);
  return true;
}

struct Flags {
  std::string track_file, robot_file = occ::ResolveShared("config/robot.yaml"), mode = "realtime",
                          lcm_url;
  double rate_hz = 500.0, duration_s = 0.0, substep_s = 0.0005, watchdog_ms = 20.0;
  uint64_t seed = 1;
  bool announce = true, check = false, allow_shared = false;
  int timeout_ms = 1000;
};

void AddFlags(CLI::App& app, Flags& f) {
  app.add_option("--track", f.track_file, "track file (sim/tracks/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--robot", f.robot_file, "robot file")->check(CLI::ExistingFile);
  app.add_option("--mode", f.mode, "realtime (wall clock) or lockstep (advance on each command)")
      ->check(CLI::IsMember({"realtime", "lockstep"}));
  app.add_option("--rate-hz", f.rate_hz, "motor-state tick rate (default 500, the CAN default)")
      ->check(CLI::Range(10.0, 10000.0));
  app.add_option("--seed", f.seed, "seed of the per-motor spread and the sensor noise");
  app.add_option(
         "--duration-s", f.duration_s,
         "simulated seconds to run (default 0: until the rear wheel passes the track's end)")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--lcm-url", f.lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or loopback ttl=0)");
  app.add_option("--announce-obstacles", f.announce,
                 "publish the track's obstacle announcements on OCC_OBSTACLE (true/false)");
  app.add_option("--lockstep-timeout-ms", f.timeout_ms,
                 "lockstep: wait this long for a command, then keep the last one (counted)")
      ->check(CLI::Range(1, 600000));
  app.add_option("--watchdog-ms", f.watchdog_ms,
                 "realtime: a command older than this sets the drives' targets to 0, as the "
                 "motor bridge's watchdog (config/motor_bridge.yaml watchdog_ms)")
      ->check(CLI::Range(1.0, 10000.0))
      ->capture_default_str();
  app.add_option("--substep-s", f.substep_s, "maximum integration substep")
      ->check(CLI::Range(1e-6, 0.01));
  occ::AddCheckFlag(app, &f.check);
  app.add_flag("--allow-shared-network", f.allow_shared,
               "\033[31mrun on a shared network (its motor states could reach a real robot's "
               "stack!); also set by occ_launch --allow-shared-network "
               "(OCC_ALLOW_SHARED_NETWORK=1)\033[0m");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"OCC physics simulator: publishes OCC_MOTOR_STATE like the motor bridge"};
  Flags f;
  AddFlags(app, f);
  CLI11_PARSE(app, argc, argv);
  if (!f.check && RefusedOnSharedNetwork(occ::ResolveLcmUrl(f.lcm_url), f.allow_shared)) return 2;
  try {
    const occ::RobotConfig robot = occ::LoadRobotConfig(f.robot_file);
    const occ::sim::Track track = occ::sim::LoadTrack(f.track_file);
    occ::sim::SimOptions so;
    so.tick_s = 1.0 / f.rate_hz;
    so.max_substep_s = f.substep_s;
    so.seed = f.seed;
    occ::sim::Simulator sim(robot, track, so);
    if (f.check) {
      occ::ReportCheckPassed("occ_sim");
      return 0;
    }
    lcm::LCM lcm(occ::ResolveLcmUrl(f.lcm_url));
    if (!lcm.good()) {
      spdlog::error("occ_sim: cannot open LCM at {}", occ::ResolveLcmUrl(f.lcm_url));
      return 1;
    }
    occ::sim::SimNodeOptions no;
    no.mode = f.mode == "lockstep" ? occ::sim::Mode::kLockstep : occ::sim::Mode::kRealtime;
    no.duration_s = f.duration_s;
    no.announce_obstacles = f.announce;
    no.lockstep_timeout = std::chrono::milliseconds(f.timeout_ms);
    no.watchdog_s = f.watchdog_ms * 1e-3;
    no.track_name = std::filesystem::path(f.track_file).filename().string();
    occ::sim::SimNode node(&lcm, &sim, no);
    spdlog::info("occ_sim: {} on {} at {} Hz ({}), f.seed {}", f.robot_file, f.track_file,
                 f.rate_hz, f.mode, f.seed);
    const int rc = node.Run(occ::InstallStopSignals());
    const occ::sim::Truth t = sim.truth();
    spdlog::info(
        "occ_sim: stopped at {:.3f} s simulated, front s = {:.1f} mm, {} commands, {} rejected, "
        "{} lockstep timeouts{}",
        sim.time_s(), t.s_front_m * 1e3, node.counters().received, node.counters().rejected,
        node.timeouts(), t.detached ? ", THE ROBOT FELL OFF (a normal force went negative)" : "");
    return rc;
  } catch (const std::exception& e) {
    spdlog::error("occ_sim: {}", e.what());
    return 2;
  }
}
