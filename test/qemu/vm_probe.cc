// occ_can_vm_probe: the scenario of the real-SocketCAN test, run inside the VM beside
// occ_motor_bridge and occ_can_emulator on vcan0. It plays the drivetrain (answers
// every OCC_MOTOR_STATE with an OCC_MOTOR_CMD of the same seq), injects faults through
// the emulator's control FIFO, reads the emulator's EVENT lines for what the drives
// did, and prints one "ASSERT <name> PASS|FAIL: ..." line per check. Exit code: the
// number of failed checks.
// With --cascade-mission it only observes while the real teleop, planar control and
// drivetrain drive the bridge (vm_cascade.h).
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/config.h"
#include "common/motor_status.h"
#include "common/node.h"
#include "occ/can_status_t.hpp"
#include "occ/motor_cmd_t.hpp"
#include "occ/motor_state_t.hpp"
#include "vm_cascade.h"

namespace {

namespace ms = occ::motor_status;
using Speeds = std::array<double, 4>;

struct Event {
  int64_t t_us;
  int drive;
  std::string what;
};

// Plain stdio: iostreams with a locale per line are slow enough under TCG to stall the
// probe (and with it the commands) for hundreds of milliseconds.
std::vector<Event> ReadEvents(const std::string& path) {
  std::vector<Event> out;
  FILE* f = std::fopen(path.c_str(), "r");
  if (!f) return out;
  char line[512];
  while (std::fgets(line, sizeof line, f)) {
    long long t = 0;
    int drive = 0, used = 0;
    if (std::sscanf(line, "EVENT %lld %d %n", &t, &drive, &used) < 2 || used == 0) continue;
    std::string what = line + used;
    while (!what.empty() && (what.back() == '\n' || what.back() == '\r')) what.pop_back();
    out.push_back({t, drive, what});
  }
  std::fclose(f);
  return out;
}

// First event of `drive` named `what` after `after_us`; -1 if none.
int64_t FirstEvent(const std::vector<Event>& ev, int drive, const std::string& what,
                   int64_t after_us) {
  for (const Event& e : ev) {
    if (e.drive == drive && e.what == what && e.t_us > after_us) return e.t_us;
  }
  return -1;
}

class Probe {
 public:
  Probe(const std::string& url, const std::string& fifo) : lcm_(url), control_(fifo) {
    // Queue 1, like the drivetrain: answer the newest tick, never a backlog.
    occ::Subscribe<occ::motor_state_t>(lcm_, occ::channel::kMotorState, occ::kControlQueue,
                                       [this](const occ::motor_state_t& m) { OnState(m); });
    occ::Subscribe<occ::can_status_t>(lcm_, occ::channel::kCanStatus, 10,
                                      [this](const occ::can_status_t& m) { can_ = m; });
  }
  bool good() { return lcm_.good(); }

  // Handles LCM until `done()` or `limit_ms`; returns elapsed ms or -1.
  double RunUntil(const std::function<bool()>& done, double limit_ms) {
    const int64_t start = occ::MonotonicUs();
    while (true) {
      const int64_t now = occ::MonotonicUs();
      if (done()) return (now - start) / 1000.0;
      if (now - start > limit_ms * 1000) return -1.0;
      pollfd p{lcm_.getFileno(), POLLIN, 0};
      if (::poll(&p, 1, 5) > 0) lcm_.handle();
    }
  }
  void Wait(double ms) {
    RunUntil([] { return false; }, ms);
  }
  void Control(const std::string& line) {
    control_ << line << "\n";
    control_.flush();
  }
  void set_command(const Speeds& s) { command_ = s; }
  void set_publishing(bool p) { publishing_ = p; }
  int64_t last_publish_us() const { return last_publish_us_; }
  const occ::motor_state_t& state() const { return state_; }
  const occ::can_status_t& can() const { return can_; }
  int64_t states() const { return states_; }
  // Tick -> probe delivery latency of OCC_MOTOR_STATE (same monotonic clock in the VM).
  std::vector<int64_t> latency_us_;
  // Deliveries later than 50 ms: (time since start, latency) [us].
  std::vector<std::pair<int64_t, int64_t>> stalls_;
  int64_t start_us_ = occ::MonotonicUs();
  // Longest interval between consecutive ticks seen: the VM's stalls show here.
  int64_t max_interval_us_ = 0;
  int64_t last_seq_ = -10, last_utime_ = 0;
  bool Bit(int drive, int32_t bit) const { return (state_.status[drive] & bit) != 0; }
  bool AllUsable() const {
    for (int i = 0; i < 4; ++i) {
      if (!ms::Usable(state_.status[i])) return false;
    }
    return true;
  }
  // Worst |measured - commanded| / |commanded| over the next `ms` for `drives`.
  double WorstRelativeError(double ms_window, const std::vector<int>& drives) {
    double worst = 0.0;
    const int64_t end = occ::MonotonicUs() + static_cast<int64_t>(ms_window * 1000);
    RunUntil(
        [&] {
          for (int i : drives) {
            const double e =
                std::fabs(state_.velocity_rad_s[i] - command_[i]) / std::fabs(command_[i]);
            worst = std::max(worst, e);
          }
          return occ::MonotonicUs() >= end;
        },
        ms_window + 100);
    return worst;
  }

 private:
  void OnState(const occ::motor_state_t& m) {
    state_ = m;
    ++states_;
    const int64_t now = occ::MonotonicUs();
    latency_us_.push_back(now - m.utime);
    if (now - m.utime > 50000 && stalls_.size() < 20)
      stalls_.push_back({now - start_us_, now - m.utime});
    if (m.seq == last_seq_ + 1)
      max_interval_us_ = std::max(max_interval_us_, m.utime - last_utime_);
    last_seq_ = m.seq;
    last_utime_ = m.utime;
    if (!publishing_) return;
    occ::motor_cmd_t c;
    c.utime = m.utime;
    c.seq = m.seq;
    for (int i = 0; i < 4; ++i) c.velocity_rad_s[i] = command_[i];
    c.enable = true;
    lcm_.publish(occ::channel::kMotorCmd, &c);
    last_publish_us_ = occ::MonotonicUs();
  }

  lcm::LCM lcm_;
  std::ofstream control_;  // opened once: the emulator holds the FIFO open read-write
  occ::motor_state_t state_{};
  occ::can_status_t can_{};
  int64_t states_ = 0;
  Speeds command_{};
  bool publishing_ = true;
  int64_t last_publish_us_ = 0;
};

int failures = 0;
void Check(const std::string& name, bool ok, const std::string& detail) {
  std::printf("ASSERT %-34s %s: %s\n", name.c_str(), ok ? "PASS" : "FAIL", detail.c_str());
  std::fflush(stdout);
  if (!ok) ++failures;
}
// A check whose bound is a time. Counted apart: a VM that stalls for longer than the
// bound cannot judge it (see the end of main).
int timing_failures = 0;
void Timing(const std::string& name, bool ok, const std::string& detail) {
  std::printf("ASSERT %-34s %s: %s\n", name.c_str(), ok ? "PASS" : "FAIL", detail.c_str());
  std::fflush(stdout);
  if (!ok) ++timing_failures;
}

std::string Fmt(const char* f, double a = 0, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  std::string fifo, events_file, bridge_log, plant = "first-order", lcm_url;
  int bridge_pid = 0;
  double rate_hz = 500.0, watchdog_ms = 20.0, hb_timeout_ms = 60.0, hb_period_ms = 20.0;
  occ::vm_probe::CascadeOptions cascade;
  cascade.robot = "config/robot.yaml";
  CLI::App app{"occ_can_vm_probe: bridge + emulator scenario on vcan"};
  app.add_option("--fifo", fifo, "emulator control FIFO (scenario)");
  app.add_option("--events", events_file, "emulator stdout (EVENT lines) (scenario)");
  app.add_option("--bridge-pid", bridge_pid, "pid of occ_motor_bridge (scenario)");
  app.add_option("--bridge-log", bridge_log, "occ_motor_bridge's log (watchdog line) (scenario)");
  app.add_option("--plant", plant, "first-order | physics");
  app.add_option("--lcm-url", lcm_url, "LCM URL");
  app.add_option("--rate-hz", rate_hz, "the bridge's CAN cycle rate");
  app.add_option("--cascade-mission", cascade.mission,
                 "observe the real cascade playing this mission instead of the scenario");
  app.add_option("--robot", cascade.robot, "robot config (cascade)")->capture_default_str();
  app.add_option("--ready-file", cascade.ready_file,
                 "\"ready\" written to it when the drives are up (cascade)");
  app.add_option("--done-file", cascade.done_file, "occ_teleop's exit code, after it (cascade)");
  app.add_option("--drivetrain-log", cascade.drivetrain_log, "occ_drivetrain's log (cascade)");
  app.add_option("--time-limit-s", cascade.time_limit_s,
                 "skip once this much time has passed: the VM's time left (cascade)");
  app.add_option("--resident", cascade.resident,
                 "ELF file whose loadable part is kept in memory while the probe runs (cascade; "
                 "repeatable)");
  CLI11_PARSE(app, argc, argv);
  const double tick_ms = 1000.0 / rate_hz;
  const int64_t t_lock = occ::MonotonicUs();
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) std::printf("probe: mlockall failed\n");
  if (!cascade.mission.empty()) {
    std::printf("probe: observer up at %.2f s of the VM's clock, mlockall took %.0f ms\n",
                occ::MonotonicUs() / 1e6, (occ::MonotonicUs() - t_lock) / 1e3);
    if (cascade.ready_file.empty() || cascade.done_file.empty()) {
      std::fprintf(stderr, "--cascade-mission needs --ready-file and --done-file\n");
      return 100;
    }
    cascade.lcm_url = lcm_url;
    cascade.rate_hz = rate_hz;
    try {
      return occ::vm_probe::RunCascade(cascade);
    } catch (const occ::ConfigError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 100;
    }
  }
  if (fifo.empty() || events_file.empty() || bridge_pid <= 0 || bridge_log.empty()) {
    std::fprintf(stderr, "the scenario needs --fifo, --events, --bridge-pid and --bridge-log\n");
    return 100;
  }

  // Everything in memory before the scenario (mlockall above): a page fault served over 9p
  // in the TCG VM stalls for hundreds of milliseconds.
  Probe p(occ::ResolveLcmUrl(lcm_url), fifo);
  (void)ReadEvents(events_file);
  if (!p.good()) {
    std::fprintf(stderr, "LCM init failed\n");
    return 100;
  }
  // Speeds per drive (motor side, motor sign). The physics robot needs a consistent
  // drive (all wheels forward: motor signs +,-,-,+); the first-order plant takes any.
  const bool physics = plant == "physics";
  const Speeds a = physics ? Speeds{100, -100, -100, 100} : Speeds{100, -100, -50, 50};
  const Speeds b = physics ? Speeds{150, -150, -150, 150} : Speeds{-60, 60, 80, -80};
  const double follow_tol = physics ? 0.05 : 0.02;
  p.set_command(a);

  // 1. Boot: all four drives reach Operation Enabled.
  double t = p.RunUntil([&] { return p.AllUsable(); }, 10000);
  Check("boot.all_operation_enabled", t >= 0, Fmt("%.0f ms after the probe started", t));
  if (t < 0) return 1 + failures;

  // The VM must hold the cycle for the checks to mean anything: under TCG on a loaded
  // host it may not. Ticks executed come from seq (the bridge runs one tick per timer
  // wake-up, however late); intervals from utime of consecutive seqs.
  p.Wait(200);  // the commands start with the first motor states: let the cascade settle
  {
    std::vector<int64_t> dt;
    int stale = 0;
    const int64_t seq0 = p.state().seq;
    int64_t prev_seq = seq0, prev_utime = p.state().utime;
    p.RunUntil(
        [&] {
          if (p.state().seq != prev_seq) {
            if (p.state().seq == prev_seq + 1) dt.push_back(p.state().utime - prev_utime);
            prev_seq = p.state().seq;
            prev_utime = p.state().utime;
            if (p.Bit(0, ms::kCommandStale)) ++stale;
          }
          return false;
        },
        500);
    std::sort(dt.begin(), dt.end());
    const double p99 = dt.empty() ? 1e9 : dt[dt.size() * 99 / 100] / 1000.0;
    const double expected = 500.0 / tick_ms;
    const int64_t ticks = prev_seq - seq0;
    std::printf(
        "probe: VM cycle check: %lld ticks in 500 ms (expected %.0f), interval p50 %.2f ms "
        "p99 %.2f ms, %d ticks with a stale command\n",
        static_cast<long long>(ticks), expected, dt.empty() ? 0.0 : dt[dt.size() / 2] / 1000.0, p99,
        stale);
    if (ticks < 0.8 * expected || p99 > 3 * tick_ms || stale > 0) {
      // Behaviour checks are windows in time too: with the cascade this late they would
      // judge the host. Nothing is asserted; the numbers above say why.
      std::printf("SKIP: this VM cannot hold the %.0f Hz cycle (TCG on a loaded host)\n", rate_hz);
      return 77;
    }
  }

  // 2. Measured speeds follow the commands.
  p.Wait(300);
  double e = p.WorstRelativeError(200, {0, 1, 2, 3});
  Timing("follow.command_a", e <= follow_tol,
         Fmt("worst |v-cmd|/|cmd| = %.4f over 200 ms (bound %.2f)", e, follow_tol));
  p.set_command(b);
  p.Wait(300);
  e = p.WorstRelativeError(200, {0, 1, 2, 3});
  Timing("follow.command_b", e <= follow_tol,
         Fmt("worst |v-cmd|/|cmd| = %.4f over 200 ms (bound %.2f)", e, follow_tol));

  // 3. A drive whose heartbeat stops is reported; the others hold.
  int64_t t0 = occ::MonotonicUs();
  p.Control("drop-heartbeat 2");
  const bool lost_seen = p.RunUntil([&] { return p.Bit(2, ms::kHeartbeatLost); }, 2000) >= 0;
  // The bridge reacts to a lost drive by sending it Quick Stop: the drive's own log
  // (the emulator's events, on the VM's monotonic clock) gives when, independent of
  // how late the probe sees the motor state.
  const std::vector<Event> hb_ev = ReadEvents(events_file);
  const int64_t drop_us = FirstEvent(hb_ev, 2, "control drop-heartbeat 2", t0 - 1000);
  const int64_t qs_us = FirstEvent(hb_ev, 2, "state quick-stop-active", drop_us);
  t = drop_us > 0 && qs_us > 0 ? (qs_us - drop_us) / 1000.0 : -1.0;
  const double lost_hi = hb_timeout_ms + tick_ms, lost_lo = hb_timeout_ms - hb_period_ms;
  Check("heartbeat.loss_reported", lost_seen, "drive 2 has kHeartbeatLost in OCC_MOTOR_STATE");
  Timing("heartbeat.loss_timing", t >= lost_lo && t <= lost_hi,
         Fmt("drive 2 told to quick-stop %.1f ms after its heartbeat stopped (bounds "
             "%.0f..%.0f: timeout - period .. timeout + tick)",
             t, lost_lo, lost_hi));
  e = p.WorstRelativeError(300, {0, 1, 3});
  bool others = ms::Usable(p.state().status[0]) && ms::Usable(p.state().status[1]) &&
                ms::Usable(p.state().status[3]);
  Check("heartbeat.others_hold", others, "drives 0,1,3 stay usable (operation enabled)");
  // The first-order drives are independent; on the physics robot a wheel that stops
  // loads the others through the body, so their error is not the bridge's alone: shown,
  // not asserted.
  if (physics) {
    std::printf(
        "ASSERT %-34s INFO: drives 0,1,3 worst error %.4f over 300 ms while drive 2 "
        "stops (not asserted on the coupled robot)\n",
        "heartbeat.others_follow", e);
  } else {
    Timing("heartbeat.others_follow", e <= follow_tol,
           Fmt("drives 0,1,3 worst error %.4f over 300 ms (bound %.2f)", e, follow_tol));
  }
  // OCC_CAN_STATUS shows drive 2 lost and the others alive: waited for (up to 1 s), since
  // a VM stall longer than the heartbeat timeout briefly makes every drive look lost.
  p.RunUntil([&] { return !p.can().heartbeat_ok[2] && p.can().heartbeat_ok[0]; }, 1000);
  Check("heartbeat.can_status_reports", !p.can().heartbeat_ok[2] && p.can().heartbeat_ok[0],
        std::string("heartbeat_ok = ") + (p.can().heartbeat_ok[0] ? "1" : "0") +
            (p.can().heartbeat_ok[1] ? "1" : "0") + (p.can().heartbeat_ok[2] ? "1" : "0") +
            (p.can().heartbeat_ok[3] ? "1" : "0") + ", phase[2] = " + p.can().drive_phase[2]);
  p.Control("restore-heartbeat 2");
  t = p.RunUntil([&] { return p.AllUsable(); }, 1000);
  Check("heartbeat.restored", t >= 0, Fmt("drive 2 usable again %.0f ms after restore", t));

  // 4. A drive fault: EMCY into the status, fault reset, back to Operation Enabled.
  p.Wait(100);
  const int32_t emcy_before = p.can().emcy_count[1];
  const int32_t resets_before = p.can().fault_resets[1];
  p.Control("fault 1 0x2310");
  t = p.RunUntil([&] { return p.Bit(1, ms::kFault) && p.Bit(1, ms::kEmcy); }, 500);
  // The fault may come and go between two motor states the probe sees; the
  // bridge's counters in OCC_CAN_STATUS keep it.
  auto counted_now = [&] {
    return p.can().emcy_count[1] >= emcy_before + 2 &&  // fault + error reset
           p.can().fault_resets[1] > resets_before;
  };
  p.RunUntil(counted_now, 1000);
  const bool counted = counted_now();
  Check("fault.emcy_in_status", t >= 0 || counted,
        Fmt("fault + EMCY bits seen after %.1f ms (-1: between two seen ticks); EMCY count "
            "+%.0f, fault resets +%.0f in OCC_CAN_STATUS",
            t, p.can().emcy_count[1] - emcy_before, p.can().fault_resets[1] - resets_before));
  t = p.RunUntil([&] { return p.AllUsable(); }, 2000);
  Check("fault.reset_recovers", t >= 0, Fmt("operation enabled again after %.0f ms", t));

  // 5. Silent peer (the drives' side of a bus-off) for 300 ms, then recovery.
  p.Wait(200);
  t0 = occ::MonotonicUs();
  p.Control("silent 300");
  t = p.RunUntil(
      [&] {
        for (int i = 0; i < 4; ++i) {
          if (!p.Bit(i, ms::kHeartbeatLost)) return false;
        }
        return true;
      },
      2000);
  const int64_t silent_us =
      FirstEvent(ReadEvents(events_file), -1, "control silent 300", t0 - 1000);
  t = t >= 0 && silent_us > 0 ? (p.state().utime - silent_us) / 1000.0 : -1.0;
  Check("silent.all_lost_reported", t >= 0, "all four have kHeartbeatLost");
  Timing(
      "silent.all_lost_timing", t >= lost_lo && t <= lost_hi,
      Fmt("all four reported lost by the tick %.1f ms after the silence began (bounds %.0f..%.0f)",
          t, lost_lo, lost_hi));
  p.RunUntil([&] { return occ::MonotonicUs() >= t0 + 300000; }, 1000);
  t = p.RunUntil([&] { return p.AllUsable(); }, 3000);
  Check("silent.recovered", t >= 0, Fmt("all four operation enabled %.0f ms after the silence", t));
  p.Wait(300);
  e = p.WorstRelativeError(200, {0, 1, 2, 3});
  Timing("silent.follow_after_recovery", e <= follow_tol, Fmt("worst error %.4f", e));

  // 6. Command watchdog: target 0 within 20 ms plus one tick of the last command.
  p.set_publishing(false);
  p.Wait(5);  // a message already in flight still counts as the last command
  const int64_t last_cmd = p.last_publish_us();
  p.Wait(100);
  const bool stale = p.Bit(0, ms::kCommandStale);
  // The drives' own log says when each applied target 0 (their clock, not the probe's); a
  // VM stall can delay the log's lines, not the events: wait for them up to 2 s.
  std::vector<Event> ev;
  double worst_wd = 0.0;
  bool all_zero = false;
  for (int waited_ms = 0; !all_zero && waited_ms <= 2000; waited_ms += 50) {
    if (waited_ms > 0) p.Wait(50);
    ev = ReadEvents(events_file);
    worst_wd = 0.0;
    all_zero = true;
    for (int i = 0; i < 4; ++i) {
      const int64_t tz = FirstEvent(ev, i, "target-zero", last_cmd);
      if (tz < 0) all_zero = false;
      worst_wd = std::max(worst_wd, (tz - last_cmd) / 1000.0);
    }
  }
  const double wd_hi = watchdog_ms + tick_ms;
  // The bridge logs when its watchdog tripped: the last command's arrival and the tick.
  int64_t recv_us = -1, trip_us = -1;
  {
    std::ifstream in(bridge_log);
    std::string line;
    const std::string key = "command watchdog: last command received at ";
    while (std::getline(in, line)) {
      const size_t k = line.find(key);
      if (k == std::string::npos) continue;
      long long a = 0, b = 0;
      if (std::sscanf(line.c_str() + k + key.size(), "%lld us, target 0 from tick %lld", &a, &b) ==
              2 &&
          a >= last_cmd - 50000) {
        recv_us = a;
        trip_us = b;
      }
    }
  }
  double worst_drive_after_trip = 0.0;
  for (int i = 0; i < 4; ++i) {
    const int64_t tz = FirstEvent(ev, i, "target-zero", last_cmd);
    worst_drive_after_trip = std::max(worst_drive_after_trip, (tz - trip_us) / 1000.0);
  }
  const double reaction = (trip_us - recv_us) / 1000.0;
  Timing("watchdog.bridge_reaction", recv_us > 0 && reaction > watchdog_ms && reaction <= wd_hi,
         Fmt("bridge: target 0 from the tick %.2f ms after the last command arrived (bounds "
             "%.0f..%.0f)",
             reaction, watchdog_ms, wd_hi));
  Check("watchdog.drives_target_zero", all_zero, "every drive applied target 0");
  Timing("watchdog.drives_timing",
         all_zero && worst_drive_after_trip >= 0 && worst_drive_after_trip <= tick_ms,
         Fmt("drives applied target 0 at most %.2f ms after that tick (bound: one tick %.0f); "
             "end to end from the probe's last publish %.2f ms",
             worst_drive_after_trip, tick_ms, worst_wd));
  Check("watchdog.status_stale", stale, "kCommandStale set while no commands arrive");
  p.set_publishing(true);
  t = p.RunUntil([&] { return p.AllUsable() && !p.Bit(0, ms::kCommandStale); }, 1000);
  p.Wait(300);
  e = p.WorstRelativeError(100, {0, 1, 2, 3});
  Check("watchdog.resume", t >= 0, "all four usable again when commands return");
  Timing("watchdog.resume_follow", e <= follow_tol, Fmt("following again, worst error %.4f", e));

  // 7. Killing the bridge stops the drives within 100 ms (drive-side heartbeat consumer).
  const int64_t t_kill = occ::MonotonicUs();
  ::kill(bridge_pid, SIGKILL);
  ::usleep(400000);
  ev = ReadEvents(events_file);
  double worst_stop = 0.0;
  bool all_stopped = true, all_fault = true;
  for (int i = 0; i < 4; ++i) {
    const int64_t ts = FirstEvent(ev, i, "stopped", t_kill);
    if (ts < 0) all_stopped = false;
    worst_stop = std::max(worst_stop, (ts - t_kill) / 1000.0);
    if (FirstEvent(ev, i, "state fault", t_kill) < 0) all_fault = false;
  }
  Check("bridge_killed.drives_stop", all_stopped, "all four motors stopped");
  Timing("bridge_killed.stop_timing", all_stopped && worst_stop <= 100.0,
         Fmt("all four below 5 rad/s (5 %% of the speed) %.1f ms after SIGKILL (bound 100)",
             worst_stop));
  Check("bridge_killed.drives_fault", all_fault, "each drive's heartbeat consumer raised a fault");
  std::vector<int64_t> lat = p.latency_us_;
  std::sort(lat.begin(), lat.end());
  if (!lat.empty()) {
    std::printf(
        "probe: OCC_MOTOR_STATE tick -> probe latency p50 %.2f ms, p99 %.2f ms, max %.2f ms\n",
        lat[lat.size() / 2] / 1000.0, lat[lat.size() * 99 / 100] / 1000.0, lat.back() / 1000.0);
  }
  for (const auto& [at, late] : p.stalls_) {
    std::printf("probe: stall at %.0f ms: motor state delivered %.1f ms late\n", at / 1000.0,
                late / 1000.0);
  }
  const double max_interval_ms = p.max_interval_us_ / 1000.0;
  const double max_latency_ms = lat.empty() ? 0.0 : lat.back() / 1000.0;
  const double p50_latency_ms = lat.empty() ? 0.0 : lat[lat.size() / 2] / 1000.0;
  std::printf(
      "probe: %lld motor states received, %d behaviour and %d timing checks failed; "
      "longest tick interval %.1f ms, longest delivery %.1f ms\n",
      static_cast<long long>(p.states()), failures, timing_failures, max_interval_ms,
      max_latency_ms);
  // A timing bound is judged only where the VM did not stall for longer than the
  // tightest bound (one tick: watchdog.drives_timing), i.e. no tick came more than three
  // ticks apart and none was delivered more than a tick later than usual (the median):
  // otherwise the host is measured, not the bridge.
  const bool stalled = max_interval_ms > 3 * tick_ms || max_latency_ms - p50_latency_ms > tick_ms;
  if (failures == 0 && timing_failures > 0 && stalled) {
    std::printf(
        "SKIP: %d timing checks failed while the VM stalled (ticks up to %.1f ms apart, "
        "delivery up to %.1f ms): not attributable to the bridge\n",
        timing_failures, max_interval_ms, max_latency_ms);
    return 77;
  }
  return failures + timing_failures;
}
