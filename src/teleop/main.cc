// occ_teleop: operator commands from a gamepad, the keyboard or a mission file.
//   in:  evdev device (--source gamepad), terminal (keyboard), YAML mission (mission)
//   in:  OCC_WHEEL_STATE  wheel_state_t  the tick clock of missions (--clock ticks)
//   out: OCC_TELEOP       teleop_t       v, omega, deadman; a stop when the source ends
//   out: OCC_OBSTACLE     obstacle_t     a mission's or the operator's announcements
//   out: OCC_ESTOP        estop_t        the operator's e-stop (gamepad, keyboard)
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "common/config.h"
#include "common/node.h"
#include "common/node_flags.h"
#include "common/share.h"
#include "teleop/raw_terminal.h"
#include "teleop/teleop_node.h"

namespace {

struct Flags {
  std::string lcm_url;
  std::string config = occ::ResolveShared("config/teleop.yaml");
  std::string source;
  std::string mission;
  std::string clock = "ticks";
  std::string device;
  bool check = false;
  bool list_devices = false;
};

// --list-devices: every event node, its by-id links and name, and whether the configured
// mapping can use it. Exit 0 if one can, 1 if none.
int ListDevices(const occ::teleop::TeleopConfig& config) {
  const auto devices = occ::teleop::ListInputDevices(config.gamepad.mapping);
  int usable = 0;
  for (const auto& d : devices) {
    std::printf("%-20s %-40s %s\n", d.node.c_str(), ("'" + d.name + "'").c_str(),
                d.problem.empty() ? "usable" : d.problem.c_str());
    for (const std::string& link : d.by_id) std::printf("%-20s   %s\n", "", link.c_str());
    usable += d.problem.empty();
  }
  std::printf(
      "%zu input devices, %d usable with the gamepad mapping of the config; configured "
      "device: %s\n",
      devices.size(), usable, config.gamepad.device.c_str());
  return usable > 0 ? 0 : 1;
}

int64_t PeriodUs(const occ::teleop::TeleopConfig& config) {
  return static_cast<int64_t>(1e6 / config.publish_rate_hz);
}

int RunMission(lcm::LCM& lcm, const occ::teleop::TeleopConfig& config, const Flags& flags) {
  const occ::teleop::Mission mission = occ::teleop::LoadMission(flags.mission);
  spdlog::info("teleop: mission {} ({} segments, {:.2f} s, {} obstacles) on the {} clock",
               flags.mission, mission.segments.size(), mission.duration_s(),
               mission.obstacles.size(), flags.clock);
  occ::teleop::MissionNode node(lcm, mission);
  occ::teleop::LoopOptions options;
  options.keep_going = [&node] { return !node.done(); };
  if (flags.clock == "ticks") {
    node.SubscribeTicks();
    options.period_us = 100000;  // nothing periodic but health
  } else {
    options.period_us = PeriodUs(config);
    options.on_timer = [&node](int64_t) { node.OnClock(occ::WallUs(), -1); };
  }
  return occ::teleop::RunLoop(lcm, node.counters(), options);
}

int RunGamepad(lcm::LCM& lcm, occ::teleop::TeleopConfig config, const Flags& flags) {
  if (!flags.device.empty()) config.gamepad.device = flags.device;
  occ::teleop::GamepadNode node(lcm, config.gamepad, config.announce);
  occ::teleop::LoopOptions options;
  options.period_us = PeriodUs(config);
  options.extra_fd = [&node] { return node.fd(); };
  options.on_readable = [&node] { node.OnReadable(); };
  options.on_timer = [&node](int64_t now_us) { node.OnTimer(now_us); };
  const int rc = occ::teleop::RunLoop(lcm, node.counters(), options);
  node.PublishStop();
  return rc;
}

int RunKeyboard(lcm::LCM& lcm, const occ::teleop::TeleopConfig& config) {
  occ::teleop::RawTerminal terminal(STDIN_FILENO);
  if (!terminal.ok()) {
    spdlog::error("teleop: --source keyboard needs a terminal on stdin");
    return 2;
  }
  std::fprintf(stderr,
               "w/s: faster/slower  a/d: turn left/right  x: straight  space: stop  "
               "q: quit\r\n"
               "announce (%.2f m ahead): 1 concave 90  2 concave 135  3 convex 270  "
               "4 I-profile  c: cancel it\r\n"
               "e: E-STOP  R: release this keyboard's e-stop\r\n",
               config.announce.distance_m);
  occ::teleop::KeyboardNode node(lcm, config.keyboard, config.announce);
  occ::teleop::LoopOptions options;
  options.period_us = PeriodUs(config);
  options.extra_fd = [] { return STDIN_FILENO; };
  options.on_readable = [&node] {
    char buf[64];
    const ssize_t n = read(STDIN_FILENO, buf, sizeof buf);
    if (n > 0) node.OnBytes(std::string(buf, static_cast<size_t>(n)));
  };
  options.on_timer = [&node](int64_t) { node.OnTimer(); };
  options.keep_going = [&node] { return !node.quit(); };
  const int rc = occ::teleop::RunLoop(lcm, node.counters(), options);
  node.PublishStop();
  std::fprintf(stderr, "\r\n");
  return rc;
}

int Run(const Flags& flags) {
  const occ::teleop::TeleopConfig config = occ::teleop::LoadTeleopConfig(flags.config);
  if (flags.source == "mission" && flags.mission.empty()) {
    throw occ::ConfigError("--source mission needs --mission FILE");
  }
  if (flags.list_devices) return ListDevices(config);
  if (flags.check) {
    if (flags.source == "mission") occ::teleop::LoadMission(flags.mission);
    occ::ReportCheckPassed("teleop");
    return 0;
  }
  lcm::LCM lcm(occ::ResolveLcmUrl(flags.lcm_url));
  if (!lcm.good()) {
    spdlog::error("teleop: cannot open LCM at {}", occ::ResolveLcmUrl(flags.lcm_url));
    return 1;
  }
  if (flags.source == "mission") return RunMission(lcm, config, flags);
  if (flags.source == "gamepad") return RunGamepad(lcm, config, flags);
  return RunKeyboard(lcm, config);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"OCC teleop: gamepad, keyboard or mission file -> OCC_TELEOP (and OCC_OBSTACLE)"};
  Flags flags;
  app.add_option("--lcm-url", flags.lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or loopback)");
  app.add_option("--config", flags.config, "teleop config")->capture_default_str();
  app.add_flag("--list-devices", flags.list_devices,
               "list the input devices, their /dev/input/by-id names and whether the gamepad "
               "mapping of --config can use them, then exit");
  app.add_option("--source", flags.source, "command source (required unless --list-devices)")
      ->check(CLI::IsMember({"gamepad", "keyboard", "mission"}));
  app.add_option("--mission", flags.mission, "mission YAML (config/missions/)");
  app.add_option("--clock", flags.clock,
                 "mission clock: ticks = utime of OCC_WHEEL_STATE (lockstep-safe), wall = timer")
      ->check(CLI::IsMember({"ticks", "wall"}))
      ->capture_default_str();
  app.add_option("--device", flags.device,
                 "gamepad: /dev/input/by-id/..., /dev/input/eventN or name:TEXT (the first usable "
                 "device whose name contains TEXT); default: the config's gamepad.device");
  occ::AddCheckFlag(app, &flags.check);
  CLI11_PARSE(app, argc, argv);
  if (flags.source.empty() && !flags.list_devices) {
    std::fprintf(stderr, "--source is required (gamepad, keyboard or mission)\n");
    return 106;  // CLI11's code for a missing required option
  }
  try {
    return Run(flags);
  } catch (const occ::ConfigError& e) {
    spdlog::error("teleop: {}", e.what());
    return 2;
  }
}
