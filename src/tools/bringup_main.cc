// occ_bringup --sign-check (./occ bringup): the first power-on check of a real robot, wheels
// off the ground, with only the motor bridge running.
//
//   OCC_MOTOR_STATE (the bridge's ticks) --> one wheel at a time: OCC_MOTOR_CMD answering
//   every tick, motor speed = motor_sign * (speed / r) * gear, the others 0, for --seconds
//
// Per wheel (FL FR RR RL) two checks: the encoder turned the commanded way by at least half
// the commanded travel while the others stayed still (the drive follows its command), and
// the operator confirms that the wheel turned FORWARD (motor_sign in the robot file is
// right). Exit 0 if all four pass, 1 naming the wheel and the fix, 2 if it cannot start
// (another node commands the drives, a drive not enabled, an e-stop, no operator).
#include <poll.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <string>

#include "common/config.h"
#include "common/motor_status.h"
#include "common/node.h"
#include "common/robot_config.h"
#include "common/share.h"
#include "occ/motor_cmd_t.hpp"
#include "occ/motor_state_t.hpp"

namespace {

constexpr const char* kWheel[4] = {"FL (front left)", "FR (front right)", "RR (rear right)",
                                   "RL (rear left)"};

struct Flags {
  bool sign_check = false;
  std::string robot = occ::ResolveShared("config/robot.yaml");
  std::string lcm_url;
  std::string answers;  // scripted operator answers, one y/n per wheel (tests)
  double speed_m_s = 0.01;
  double seconds = 2.0;
};

class Bench {
 public:
  explicit Bench(const std::string& url) : lcm_(url) {
    occ::Subscribe<occ::motor_state_t>(lcm_, occ::channel::kMotorState, 100,
                                       [this](const occ::motor_state_t& m) { OnTick(m); });
    occ::Subscribe<occ::motor_cmd_t>(lcm_, occ::channel::kMotorCmd, 100,
                                     [this](const occ::motor_cmd_t& m) { OnCommand(m); });
  }
  bool good() { return lcm_.good(); }
  // Handles LCM for `s` seconds, answering every tick with `command_`.
  void Run(double s) {
    const int64_t end = occ::MonotonicUs() + static_cast<int64_t>(s * 1e6);
    for (int64_t now = occ::MonotonicUs(); now < end; now = occ::MonotonicUs()) {
      pollfd fd{lcm_.getFileno(), POLLIN, 0};
      if (::poll(&fd, 1, static_cast<int>(std::max<int64_t>((end - now) / 1000, 1))) > 0) {
        lcm_.handle();
      }
    }
  }
  void Command(const std::array<double, 4>& v) { command_ = v; }
  void Listen(bool answer) { answering_ = answer; }
  const occ::motor_state_t& last() const { return last_; }
  int64_t ticks() const { return ticks_; }
  int64_t foreign_commands() const { return foreign_; }

 private:
  void OnTick(const occ::motor_state_t& m) {
    last_ = m;
    ++ticks_;
    if (!answering_) return;
    occ::motor_cmd_t c{};
    c.utime = m.utime;
    c.seq = m.seq;
    for (int i = 0; i < 4; ++i) c.velocity_rad_s[i] = command_[i];
    c.enable = true;
    sent_seq_ = m.seq;
    lcm_.publish(occ::channel::kMotorCmd, &c);
  }
  void OnCommand(const occ::motor_cmd_t& m) {
    if (!answering_ || m.seq != sent_seq_) ++foreign_;  // not ours
  }

  lcm::LCM lcm_;
  occ::motor_state_t last_{};
  std::array<double, 4> command_{};
  int64_t ticks_ = 0, foreign_ = 0, sent_seq_ = -1;
  bool answering_ = false;
};

// 2 when the check cannot start, else 0.
int Preflight(Bench& bench) {
  bench.Run(0.5);
  if (bench.ticks() == 0) {
    spdlog::error("no OCC_MOTOR_STATE ticks: start the motor bridge (and only it) first");
    return 2;
  }
  if (bench.foreign_commands() > 0) {
    spdlog::error(
        "another node commands the drives ({} OCC_MOTOR_CMD in 0.5 s; the drivetrain?):"
        " stop it, the sign check commands the bridge alone",
        bench.foreign_commands());
    return 2;
  }
  bench.Listen(true);
  bench.Run(1.0);  // zero commands: the bridge enables the drives
  for (int i = 0; i < 4; ++i) {
    const int32_t s = bench.last().status[i];
    if (s & occ::motor_status::kEstop) {
      spdlog::error("an e-stop holds the drives: release it first (./occ estop --release)");
      return 2;
    }
    if (!occ::motor_status::Usable(s)) {
      spdlog::error("drive {} is not usable (status 0x{:x}: {})", kWheel[i], s,
                    occ::motor_status::UnusableReasons(s));
      return 2;
    }
  }
  return 0;
}

bool Ask(const Flags& f, int wheel) {
  if (!f.answers.empty()) return f.answers[static_cast<size_t>(wheel)] == 'y';
  std::printf("  Did wheel %s turn FORWARD (the robot's driving direction)? [y/n] ", kWheel[wheel]);
  std::fflush(stdout);
  std::string line;
  std::getline(std::cin, line);
  return !line.empty() && (line[0] == 'y' || line[0] == 'Y');
}

// One wheel forward for f.seconds; returns true if both checks pass.
bool CheckWheel(Bench& bench, const occ::RobotConfig& robot, const Flags& f, int wheel) {
  const double motor = f.speed_m_s / robot.geometry.wheel_radius_m * robot.gear_ratio;
  std::array<double, 4> cmd{};
  cmd[wheel] = robot.motor_sign[wheel] * motor;
  std::printf("%s: forward at %.0f mm/s for %.1f s (motor %+.0f rad/s) ...\n", kWheel[wheel],
              1e3 * f.speed_m_s, f.seconds, cmd[wheel]);
  std::fflush(stdout);
  const occ::motor_state_t before = bench.last();
  bench.Command(cmd);
  bench.Run(f.seconds);
  bench.Command({});
  bench.Run(0.5);  // stop before the next wheel
  const occ::motor_state_t after = bench.last();
  const double expected = f.speed_m_s * f.seconds;
  bool still = true;
  double travel = 0.0;
  for (int i = 0; i < 4; ++i) {
    const double t = (after.position_rad[i] - before.position_rad[i]) * robot.motor_sign[i] /
                     robot.gear_ratio * robot.geometry.wheel_radius_m;
    if (i == wheel) travel = t;
    if (i != wheel && std::fabs(t) > 0.1 * expected) still = false;
  }
  const bool encoder = travel >= 0.5 * expected && still;
  std::printf("  encoder: %+.1f mm of %.1f mm commanded%s -> %s\n", 1e3 * travel, 1e3 * expected,
              still ? ", the others still" : ", ANOTHER WHEEL MOVED", encoder ? "ok" : "FAIL");
  if (!encoder) {
    std::printf("  the drive did not follow: check its wiring, node id and encoder%s\n",
                travel < 0 ? " (it turned backwards: encoder or motor phases reversed)" : "");
    return false;
  }
  if (!Ask(f, wheel)) {
    std::printf("  FAIL: %s turned backwards: motor_sign[%d] in %s should be %+.0f\n",
                kWheel[wheel], wheel, f.robot.c_str(), -robot.motor_sign[wheel]);
    return false;
  }
  std::printf("  operator: forward -> ok\n");
  return true;
}

int SignCheck(const Flags& f) {
  const occ::RobotConfig robot = occ::LoadRobotConfig(f.robot);
  if (!f.answers.empty() && f.answers.size() != 4) {
    throw occ::ConfigError("--answers: give one y or n per wheel (FL FR RR RL), e.g. yyyy");
  }
  if (f.answers.empty() && !isatty(STDIN_FILENO)) {
    throw occ::ConfigError("the sign check needs an operator at a terminal (or --answers)");
  }
  Bench bench(occ::ResolveLcmUrl(f.lcm_url));
  if (!bench.good()) throw std::runtime_error("LCM initialisation failed");
  if (const int rc = Preflight(bench)) return rc;
  int failed = 0;
  for (int wheel = 0; wheel < 4; ++wheel) failed += !CheckWheel(bench, robot, f, wheel);
  bench.Run(0.2);
  std::printf("sign check: %s (%d of 4 wheels)\n", failed == 0 ? "PASS" : "FAIL", 4 - failed);
  return failed == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Flags f;
  CLI::App app{"occ_bringup: first power-on checks of a real robot (wheels off the ground)"};
  app.add_flag("--sign-check", f.sign_check,
               "each wheel in turn forward for --seconds: encoder direction and the operator's "
               "confirmation against the robot file's motor_sign");
  app.add_option("--robot", f.robot, "robot file")->capture_default_str();
  app.add_option("--speed-m-s", f.speed_m_s, "rim speed of the test")
      ->check(CLI::Range(0.001, 0.05))
      ->capture_default_str();
  app.add_option("--seconds", f.seconds, "per wheel")
      ->check(CLI::Range(0.5, 10.0))
      ->capture_default_str();
  app.add_option("--answers", f.answers, "the operator's answers, one y/n per wheel (scripted)");
  app.add_option("--lcm-url", f.lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or loopback)");
  CLI11_PARSE(app, argc, argv);
  if (!f.sign_check) {
    std::printf("%s", app.help().c_str());
    return 2;
  }
  try {
    return SignCheck(f);
  } catch (const occ::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
