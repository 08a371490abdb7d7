// occ_motor_bridge: LCM <-> CANopen CiA 402 for the four wheel drives.
//
//   OCC_MOTOR_CMD (motor_cmd_t, queue 16) --> MotorBridge --> SYNC + RPDO x4 on CAN
//   CAN TPDO x8, heartbeats, EMCY, errors --> MotorBridge --> OCC_MOTOR_STATE every tick
//                                                          --> OCC_CAN_STATUS, OCC_HEALTH at 10 Hz
// The CAN cycle (timerfd at rate_hz) is the clock of the whole cascade.
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <lcm/lcm-cpp.hpp>
#include <memory>

#include "canopen/bus_load.h"
#include "canopen/can_socket.h"
#include "canopen/local_bus.h"
#include "common/config.h"
#include "common/node.h"
#include "common/node_flags.h"
#include "common/share.h"
#include "motor_bridge/estop_latch.h"
#include "motor_bridge/motor_bridge.h"
#include "motor_bridge/motor_bridge_config.h"
#include "motor_bridge/motor_bridge_lcm.h"
#include "occ/estop_t.hpp"

namespace occ::motor_bridge {
namespace {

struct Flags {
  std::string config = occ::ResolveShared("config/motor_bridge.yaml");
  std::string robot = occ::ResolveShared("config/robot.yaml");
  std::string interface;
  std::string estop_latch;
  bool virtual_bus = false;
  double rate_hz = 0.0;
  bool allow_overload = false;
  bool bus_load_only = false;
  bool lock_memory = false;
  bool check = false;
  std::string lcm_url;
};

// Owns a periodic CLOCK_MONOTONIC timerfd.
class PeriodicTimer {
 public:
  explicit PeriodicTimer(double rate_hz) : fd_(timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK)) {
    if (fd_ < 0) throw std::runtime_error("timerfd_create failed");
    const long period_ns = static_cast<long>(1e9 / rate_hz);
    itimerspec spec{};
    spec.it_interval.tv_sec = period_ns / 1000000000L;
    spec.it_interval.tv_nsec = period_ns % 1000000000L;
    spec.it_value = spec.it_interval;
    if (timerfd_settime(fd_, 0, &spec, nullptr) != 0) {
      ::close(fd_);
      throw std::runtime_error("timerfd_settime failed");
    }
  }
  ~PeriodicTimer() { ::close(fd_); }
  PeriodicTimer(const PeriodicTimer&) = delete;
  PeriodicTimer& operator=(const PeriodicTimer&) = delete;
  int fd() const { return fd_; }
  // Expirations since the last call (0 if none).
  uint64_t Expirations() {
    uint64_t n = 0;
    return ::read(fd_, &n, sizeof n) == static_cast<ssize_t>(sizeof n) ? n : 0;
  }

 private:
  int fd_;
};

void LogDriveChanges(const CanStatus& now, std::array<DriveReport, 4>* before) {
  for (int i = 0; i < 4; ++i) {
    const DriveReport& d = now.drives[i];
    DriveReport& b = (*before)[i];
    if (d.phase != b.phase)
      spdlog::info("drive {}: {} -> {}", i, ToString(b.phase), ToString(d.phase));
    if (d.statusword != b.statusword) {
      spdlog::info("drive {}: statusword 0x{:04X} ({})", i, d.statusword,
                   canopen::cia402::ToString(canopen::cia402::DecodeStatusword(d.statusword)));
    }
    if (d.emcy_count != b.emcy_count) spdlog::warn("drive {}: EMCY 0x{:04X}", i, d.emcy_code);
    if (d.fault_latched && !b.fault_latched) {
      spdlog::error("drive {}: faulted again after {} fault resets: left faulted", i,
                    d.fault_resets);
    }
    if (d.emcy_stop != b.emcy_stop) {
      spdlog::warn("drive {}: {}", i,
                   d.emcy_stop ? "quick stop (EMCY policy)" : "EMCY error reset: released");
    }
    if (d.sdo_failure != b.sdo_failure && !d.sdo_failure.empty()) {
      spdlog::error("drive {}: SDO set-up failed: {}", i, d.sdo_failure);
    }
    b = d;
  }
}

// The bridge's side of the bus: SocketCAN (configured by libsocketcan unless virtual), or
// a local bus to occ_can_emulator (local:NAME). The kernel passes only the frames of the
// configured drives (CAN_RAW_FILTER) and error frames.
std::unique_ptr<canopen::FrameTransport> OpenBus(const MotorBridgeConfig& config) {
  std::string local;
  if (canopen::IsLocalBus(config.interface, &local)) {
    return std::make_unique<canopen::LocalBus>(local, canopen::LocalBusRole::kMaster);
  }
  if (!config.virtual_bus) {
    canopen::ConfigureCanInterface(config.interface, config.bitrate_bit_s, config.restart_ms);
  }
  canopen::CanSocketOptions socket_options;
  socket_options.interface = config.interface;
  socket_options.virtual_bus = config.virtual_bus;
  socket_options.accept_ids = ReceivedIds(config);
  return std::make_unique<canopen::CanSocket>(socket_options);
}

void LogRejects(const MotorBridge& bridge, CommandRejects* before) {
  const CommandRejects& r = bridge.rejects();
  if (r.total() == before->total()) return;
  spdlog::warn(
      "OCC_MOTOR_CMD rejected so far: {} non-finite, {} going backwards, {} too far ahead of "
      "the newest tick",
      r.non_finite, r.backwards, r.future);
  *before = r;
}

void LoadLatch(const std::string& path, MotorBridge* bridge) {
  if (path.empty()) return;
  for (const std::string& holder : LoadEstopLatch(path)) bridge->OnEstop(holder, true);
  if (bridge->estop_engaged()) {
    spdlog::warn("e-stop latched by {} (from {}): drives stay stopped until they release it",
                 bridge->estop().holders(), path);
  }
}

// An operator's estop_t: applied, written to the latch file (if any), logged.
void HandleEstop(const occ::estop_t& m, const std::string& latch, MotorBridge* bridge) {
  if (!ApplyEstop(bridge->estop(), m.source, m.engaged, m.reason, "motor_bridge")) return;
  if (latch.empty()) return;
  try {  // written only when the holders change: a repeated engage writes nothing
    SaveEstopLatch(latch, bridge->estop().holder_list());
  } catch (const std::exception& e) {  // the e-stop still holds, in memory
    spdlog::error("{}", e.what());
  }
}

int Run(const MotorBridgeConfig& config, const Flags& flags) {
  const std::unique_ptr<canopen::FrameTransport> bus = OpenBus(config);
  canopen::FrameTransport& socket = *bus;
  lcm::LCM lcm(ResolveLcmUrl(flags.lcm_url));
  if (!lcm.good()) throw std::runtime_error("LCM initialisation failed");

  MotorBridge bridge(config, socket);
  HealthCounters health;
  Subscribe<occ::motor_cmd_t>(lcm, channel::kMotorCmd, kControlQueue,
                              [&](const occ::motor_cmd_t& m) {
                                ++health.received;
                                if (!bridge.OnCommand(FromLcm(m), MonotonicUs())) ++health.rejected;
                              });
  LoadLatch(flags.estop_latch, &bridge);
  Subscribe<occ::estop_t>(lcm, channel::kEstop, 16, [&](const occ::estop_t& m) {
    HandleEstop(m, flags.estop_latch, &bridge);
  });
  PeriodicTimer timer(config.rate_hz);
  std::atomic<bool>& stop = InstallStopSignals();
  const int64_t status_period_us = static_cast<int64_t>(1e6 / config.status_rate_hz);
  int64_t next_status_us = MonotonicUs();
  std::array<DriveReport, 4> reported{};
  CommandRejects rejects_reported;
  bool was_fresh = false;
  bridge.Start(MonotonicUs());
  spdlog::info("motor bridge on {} ({}), {} Hz", config.interface,
               config.virtual_bus ? "virtual bus" : "configured by libsocketcan", config.rate_hz);

  while (!stop.load()) {
    // While drives are being set up, SDO answers are handled as they come; once all run,
    // frames wait for the tick (one wake-up per cycle instead of one per burst).
    const bool setting_up = !bridge.AllRunning();
    pollfd fds[3] = {{timer.fd(), POLLIN, 0},
                     {lcm.getFileno(), POLLIN, 0},
                     {setting_up ? socket.fd() : -1, POLLIN, 0}};
    if (::poll(fds, 3, 100) < 0) continue;  // EINTR from a stop signal
    if (fds[1].revents & POLLIN) lcm.handle();
    if (fds[2].revents & POLLIN) bridge.ProcessReceived(MonotonicUs());
    if (fds[0].revents & POLLIN) {
      const uint64_t n = timer.Expirations();
      if (n > 1) health.dropped += static_cast<int64_t>(n - 1);  // late: one tick, not a burst
      if (n > 0) {
        const int64_t t0 = MonotonicUs();
        const MotorState s = bridge.Tick(t0);
        const bool fresh = bridge.CommandFresh(t0);
        if (was_fresh && !fresh) {
          spdlog::warn(
              "command watchdog: last command received at {} us, target 0 from tick {} us "
              "({:.2f} ms later)",
              bridge.last_command_us(), t0, (t0 - bridge.last_command_us()) / 1000.0);
        }
        was_fresh = fresh;
        const occ::motor_state_t msg = ToLcm(s);
        lcm.publish(channel::kMotorState, &msg);
        health.last_seq = s.seq;
        health.RecordStep(static_cast<double>(MonotonicUs() - t0));
      }
    }
    const int64_t now = MonotonicUs();
    if (now >= next_status_us) {
      next_status_us = now + status_period_us;
      LogDriveChanges(bridge.status(), &reported);
      LogRejects(bridge, &rejects_reported);
      // Under an e-stop the bridge works as it should with the drives held: ready once booted.
      health.ready = bridge.estop_engaged() ? bridge.AllBooted() : bridge.AllRunning();
      health.state = bridge.estop_engaged() ? "E-STOP by " + bridge.estop().holders()
                     : health.ready         ? "running"
                                            : "starting/degraded";
      health.stale = 0;
      const occ::can_status_t can_status = ToLcm(bridge.status(), config.interface, now);
      lcm.publish(channel::kCanStatus, &can_status);
      const occ::health_t health_msg = occ::ToLcm("motor_bridge", health, WallUs());
      lcm.publish(channel::kHealth, &health_msg);
    }
  }
  bridge.Shutdown();
  spdlog::info("motor bridge stopped: quick stop sent to running drives");
  return 0;
}

}  // namespace
}  // namespace occ::motor_bridge

int main(int argc, char** argv) {
  using namespace occ::motor_bridge;
  Flags flags;
  CLI::App app{"occ_motor_bridge: LCM <-> CANopen CiA 402 drives over SocketCAN"};
  app.add_option("--config", flags.config, "config file")->capture_default_str();
  app.add_option("--robot", flags.robot,
                 "robot file: its motors' no-load speed is the target clamp and 0x6080")
      ->capture_default_str();
  app.add_option("--interface", flags.interface,
                 "CAN interface (overrides the config); local:NAME: a bus to occ_can_emulator "
                 "--interface local:NAME in this network namespace");
  app.add_option("--estop-latch", flags.estop_latch,
                 "file that keeps an engaged e-stop across restarts of the bridge (the robot "
                 "graph: the run folder); without it the latch lives in memory");
  app.add_flag("--virtual-bus", flags.virtual_bus,
               "vcan: skip bitrate, restart-ms and state calls (libsocketcan)");
  app.add_option("--rate-hz", flags.rate_hz, "CAN cycle rate (overrides the config)");
  app.add_flag("--allow-bus-overload", flags.allow_overload,
               "start even if the worst-case bus load exceeds max_bus_load_percent");
  app.add_flag("--bus-load", flags.bus_load_only, "print the bus-load figure and exit");
  app.add_option("--lcm-url", flags.lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or loopback)");
  app.add_flag("--lock-memory", flags.lock_memory,
               "mlockall: no page faults in the loop (real-time use; not under ASan)");
  occ::AddCheckFlag(app, &flags.check);
  CLI11_PARSE(app, argc, argv);
  try {
    MotorBridgeConfig config = LoadMotorBridgeConfig(flags.config, flags.robot);
    if (!flags.interface.empty()) config.interface = flags.interface;
    if (flags.virtual_bus) config.virtual_bus = true;
    if (flags.rate_hz > 0.0) config.rate_hz = flags.rate_hz;
    const auto frames = CyclicFrames(config);
    const occ::canopen::BusLoad load = occ::canopen::ComputeBusLoad(frames, config.bitrate_bit_s);
    std::printf("bus load, 4 drives at %.0f Hz:\n%s\n", config.rate_hz,
                occ::canopen::DescribeBusLoad(frames, config.bitrate_bit_s).c_str());
    std::fflush(stdout);
    const bool over = load.worst_percent > config.max_bus_load_percent;
    if (flags.bus_load_only) return over ? 3 : 0;
    if (over && !flags.allow_overload) {
      spdlog::error(
          "worst-case bus load {:.1f} % exceeds {:.0f} %: refusing to start "
          "(lower rate_hz, or --allow-bus-overload)",
          load.worst_percent, config.max_bus_load_percent);
      return 3;
    }
    if (over)
      spdlog::warn("worst-case bus load {:.1f} % exceeds the limit: overridden",
                   load.worst_percent);
    if (flags.check) {
      occ::ReportCheckPassed("motor_bridge");
      return 0;
    }
    if (flags.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
      spdlog::warn("mlockall failed: running with pageable memory");
    }
    return Run(config, flags);
  } catch (const occ::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
