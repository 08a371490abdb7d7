// occ_can_emulator: four CiA 402 drives on a CAN interface, for running the real motor
// bridge against emulated hardware (in the QEMU tests, on vcan0).
//
//   CAN (SYNC, RPDO, NMT, SDO, bridge heartbeat) --> 4 EmulatedDrive --> MotorPlant
//   CAN (TPDO, heartbeats, EMCY) <--'
//   --control FIFO lines: "drop-heartbeat I", "restore-heartbeat I", "fault I [CODE]",
//                         "silent MS"  (I = drive index 0..3, FL FR RR RL)
//   stdout: "EVENT <monotonic us> <drive> <what>" lines for the tests.
#include <fcntl.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "can_emulator/can_emulator.h"
#include "can_emulator/plant_factory.h"
#include "canopen/can_socket.h"
#include "canopen/local_bus.h"
#include "common/config.h"
#include "common/node.h"
#include "common/share.h"
#include "motor_bridge/motor_bridge_config.h"

namespace occ::can_emulator {
namespace {

struct Flags {
  std::string config = occ::ResolveShared("config/motor_bridge.yaml");
  std::string interface = "vcan0";
  bool allow_real_interface = false;
  std::string plant = "first-order";
  std::string robot = occ::ResolveShared("config/robot.yaml");
  std::string track;
  std::string control;
  double rate_hz = 1000.0;
  double timer_hz = 100.0;
  bool lock_memory = false;
};

// Per-drive edges worth a line: 402 state, target zero/non-zero, motor stopped/moving.
class EventLog {
 public:
  void Update(int64_t now_us, const CanEmulator& emu) {
    for (int i = 0; i < 4; ++i) {
      const EmulatedDrive& d = emu.drive(i);
      if (d.state() != state_[i]) {
        state_[i] = d.state();
        Print(now_us, i, std::string("state ") + canopen::cia402::ToString(state_[i]));
      }
      const bool zero = d.TargetRadS() == 0.0;
      if (zero != target_zero_[i]) {
        target_zero_[i] = zero;
        Print(now_us, i, zero ? "target-zero" : "target-nonzero");
      }
      const double v = std::fabs(emu.plant().Read(i).velocity_rad_s);
      // 5 rad/s: 5 % of the test speeds, above the encoder's 3 rad/s per-ms resolution.
      if (moving_[i] && v < 5.0) {
        moving_[i] = false;
        Print(now_us, i, "stopped");
      } else if (!moving_[i] && v > 10.0) {
        moving_[i] = true;
        Print(now_us, i, "moving");
      }
    }
  }
  static void Print(int64_t now_us, int drive, const std::string& what) {
    std::printf("EVENT %lld %d %s\n", static_cast<long long>(now_us), drive, what.c_str());
    std::fflush(stdout);
  }

 private:
  std::array<canopen::cia402::State, 4> state_{};
  std::array<bool, 4> target_zero_{true, true, true, true};
  std::array<bool, 4> moving_{};
};

void HandleControl(const std::string& line, int64_t now_us, CanEmulator& emu) {
  std::istringstream in(line);
  std::string cmd;
  in >> cmd;
  int arg = -1;
  in >> arg;
  const bool drive_ok = arg >= 0 && arg < 4;
  if (cmd == "drop-heartbeat" && drive_ok) {
    emu.DropHeartbeat(arg, true);
  } else if (cmd == "restore-heartbeat" && drive_ok) {
    emu.DropHeartbeat(arg, false);
  } else if (cmd == "fault" && drive_ok) {
    std::string code = "0x1000";
    in >> code;
    emu.InjectFault(arg, static_cast<uint16_t>(std::stoul(code, nullptr, 0)));
  } else if (cmd == "silent" && arg > 0) {
    emu.GoSilent(now_us, 1000LL * arg);
  } else {
    spdlog::warn("unknown control line '{}'", line);
    return;
  }
  EventLog::Print(now_us, drive_ok ? arg : -1, "control " + line);
}

// The emulator's side of the bus: a local bus (local:NAME) or a SocketCAN interface.
std::unique_ptr<canopen::FrameTransport> OpenBus(const std::string& interface) {
  std::string local;
  if (canopen::IsLocalBus(interface, &local)) {
    return std::make_unique<canopen::LocalBus>(local, canopen::LocalBusRole::kDevices);
  }
  canopen::CanSocketOptions so;
  so.interface = interface;
  so.virtual_bus = true;
  so.receive_error_frames = false;
  return std::make_unique<canopen::CanSocket>(so);
}

// Emulated drives on a CAN controller would answer for, or collide with, a real robot's
// drives: refused unless forced. True if refused.
bool RefuseRealInterface(const Flags& flags) {
  if (flags.allow_real_interface || !canopen::IsHardwareInterface(flags.interface)) return false;
  spdlog::error(
      "{} is a hardware CAN interface: emulated drives there would share a bus with real "
      "ones. Use vcan0 or local:NAME, or pass --allow-real-interface if you mean it.",
      flags.interface);
  return true;
}

int Run(const Flags& flags) {
  motor_bridge::MotorBridgeConfig config = motor_bridge::LoadMotorBridgeConfig(flags.config);
  config.interface = flags.interface;
  std::array<DriveParams, 4> drives;
  for (int i = 0; i < 4; ++i) {
    drives[i].node = config.node_ids[i];
    drives[i].units = config.units;
  }
  std::unique_ptr<canopen::FrameTransport> bus = OpenBus(config.interface);
  canopen::FrameTransport& socket = *bus;
  const double dt_s = 1.0 / flags.rate_hz;
  CanEmulator emu(socket, MakePlant(flags.plant, flags.robot, flags.track, dt_s), drives);

  // The timer only drives heartbeats and the plant while no SYNC comes (bridge gone);
  // SYNC-driven stepping keeps the emulator's wake-ups low in a slow VM.
  const int timer = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
  if (timer < 0) throw std::runtime_error("timerfd_create failed");
  itimerspec spec{};
  spec.it_interval.tv_nsec = static_cast<long>(1e9 / flags.timer_hz);
  spec.it_value = spec.it_interval;
  timerfd_settime(timer, 0, &spec, nullptr);
  // O_RDWR keeps a writer open, so the FIFO never reports end-of-file.
  const int control =
      flags.control.empty() ? -1 : ::open(flags.control.c_str(), O_RDWR | O_NONBLOCK);
  if (!flags.control.empty() && control < 0)
    throw std::runtime_error("cannot open " + flags.control);
  std::string pending;

  std::atomic<bool>& stop = InstallStopSignals();
  EventLog events;
  const int64_t dt_us = static_cast<int64_t>(dt_s * 1e6);
  int64_t plant_us = MonotonicUs();
  emu.PowerOn(MonotonicUs());
  EventLog::Print(MonotonicUs(), -1, "powered-on plant=" + flags.plant);
  bool was_silent = false;
  while (!stop.load()) {
    pollfd fds[3] = {{timer, POLLIN, 0}, {socket.fd(), POLLIN, 0}, {control, POLLIN, 0}};
    if (::poll(fds, control >= 0 ? 3 : 2, 100) < 0) continue;
    const int64_t now = MonotonicUs();
    // The plant catches up with real time in dt_s steps before any frame is answered,
    // so a TPDO carries the motor as it is at the SYNC.
    // Motion events carry the time of the plant step they happened in, not of the wake-up.
    for (int k = 0; plant_us + dt_us <= now && k < 100; ++k) {
      emu.StepPlant(dt_s);
      plant_us += dt_us;
      events.Update(plant_us, emu);
    }
    if (plant_us + 100 * dt_us < now) plant_us = now;  // stalled: do not race to catch up
    if (fds[1].revents & POLLIN) {
      emu.ProcessFrames(now);
      events.Update(now, emu);  // a target takes effect at SYNC: log it then
    }
    if (fds[0].revents & POLLIN) {
      uint64_t n = 0;
      (void)::read(timer, &n, sizeof n);
      emu.ProcessFrames(now);
      events.Update(now, emu);
      if (emu.silent(now) != was_silent) {
        was_silent = emu.silent(now);
        EventLog::Print(now, -1, was_silent ? "silent-start" : "silent-end");
      }
    }
    if (control >= 0 && (fds[2].revents & POLLIN)) {
      char buf[256];
      const ssize_t r = ::read(control, buf, sizeof buf);
      if (r > 0) pending.append(buf, static_cast<size_t>(r));
      for (size_t nl; (nl = pending.find('\n')) != std::string::npos;) {
        const std::string line = pending.substr(0, nl);
        pending.erase(0, nl + 1);
        if (!line.empty()) HandleControl(line, MonotonicUs(), emu);
      }
    }
  }
  if (control >= 0) ::close(control);
  ::close(timer);
  return 0;
}

}  // namespace
}  // namespace occ::can_emulator

int main(int argc, char** argv) {
  occ::can_emulator::Flags flags;
  CLI::App app{"occ_can_emulator: four CiA 402 drives on a CAN interface"};
  app.add_option("--config", flags.config, "motor bridge config (node ids, units)")
      ->capture_default_str();
  app.add_option("--interface", flags.interface,
                 "CAN interface: a vcan, or local:NAME (a bus to occ_motor_bridge --interface "
                 "local:NAME in this network namespace); the config's interface is not used")
      ->capture_default_str();
  app.add_flag("--allow-real-interface", flags.allow_real_interface,
               "\033[31mrun on a hardware CAN interface (the emulated drives would share the bus "
               "with real ones!)\033[0m");
  app.add_option("--plant", flags.plant, "first-order | physics")->capture_default_str();
  app.add_option("--robot", flags.robot, "robot config for the physics plant")
      ->capture_default_str();
  app.add_option("--track", flags.track, "track file for the physics plant (default: flat plate)");
  app.add_option("--control", flags.control, "FIFO of fault-injection lines");
  app.add_option("--rate-hz", flags.rate_hz, "plant step rate")->capture_default_str();
  app.add_option("--timer-hz", flags.timer_hz, "wake-up rate without SYNC (heartbeats, events)")
      ->capture_default_str();
  app.add_flag("--lock-memory", flags.lock_memory, "mlockall (real-time use; not under ASan)");
  CLI11_PARSE(app, argc, argv);
  if (occ::can_emulator::RefuseRealInterface(flags)) return 2;
  if (flags.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    spdlog::warn("mlockall failed: running with pageable memory");
  }
  try {
    return occ::can_emulator::Run(flags);
  } catch (const occ::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
