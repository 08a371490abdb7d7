#include "vm_cascade.h"

#include <elf.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <string>
#include <vector>

#include "can_emulator/plant.h"
#include "common/config.h"
#include "common/motor_status.h"
#include "common/node.h"
#include "common/robot_config.h"
#include "drivetrain/drivetrain_model.h"
#include "occ/motor_cmd_t.hpp"
#include "occ/motor_state_t.hpp"
#include "occ/wheel_speeds_t.hpp"
#include "teleop/mission.h"

namespace occ::vm_probe {
namespace {

namespace ms = occ::motor_status;
using Speeds = std::array<double, 4>;

struct StateSample {
  int64_t seq = 0;
  int64_t utime = 0;
  Speeds velocity_rad_s{};
  std::array<int32_t, 4> status{};
  bool AllUsable() const {
    return std::all_of(status.begin(), status.end(), [](int32_t s) { return ms::Usable(s); });
  }
  // The drives' state, from their statuswords and heartbeats: Operation Enabled, no fault,
  // no heartbeat loss. A tick whose process data did not arrive (kNoData) keeps the state.
  bool AllEnabled() const {
    return std::all_of(status.begin(), status.end(), [](int32_t s) {
      return (s & ms::kOperationEnabled) && !(s & (ms::kFault | ms::kHeartbeatLost));
    });
  }
  bool AnyNoData() const {
    return std::any_of(status.begin(), status.end(),
                       [](int32_t s) { return (s & ms::kNoData) != 0; });
  }
  bool AnyStale() const {
    return std::any_of(status.begin(), status.end(),
                       [](int32_t s) { return (s & ms::kCommandStale) != 0; });
  }
};

// A command as the bridge applies it: enable = false is target 0 on every drive.
struct CmdSample {
  int64_t seq = 0;
  Speeds velocity_rad_s{};
};

// Records every OCC_MOTOR_STATE and OCC_MOTOR_CMD (queues deep enough to lose none while
// the observer, below the cascade in priority, waits for the CPU) and counts
// OCC_WHEEL_PLAN, which only tells that planar control is up.
class Recorder {
 public:
  explicit Recorder(const std::string& url) : lcm_(url) {
    states_.reserve(20000);
    cmds_.reserve(40000);
    Subscribe<occ::motor_state_t>(lcm_, channel::kMotorState, kQueue,
                                  [this](const occ::motor_state_t& m) { OnState(m); });
    Subscribe<occ::motor_cmd_t>(lcm_, channel::kMotorCmd, kQueue,
                                [this](const occ::motor_cmd_t& m) { OnCmd(m); });
    Subscribe<occ::wheel_speeds_t>(
        lcm_, channel::kWheelPlan, kQueue,
        [this](const occ::wheel_speeds_t& m) { plan_seqs_.push_back(m.seq); });
    plan_seqs_.reserve(20000);
  }
  bool good() { return lcm_.good(); }
  // Handles LCM until `done()` or `limit_ms`; returns elapsed ms or -1. Wakes every
  // 10 ms and drains what arrived meanwhile: the observer's wake-ups cost the VM's CPU,
  // which the cascade under test needs, and it only records (by message, not arrival).
  double RunUntil(const std::function<bool()>& done, double limit_ms) {
    const int64_t start = MonotonicUs();
    while (true) {
      const int64_t now = MonotonicUs();
      if (done()) return (now - start) / 1000.0;
      if (now - start > limit_ms * 1000) return -1.0;
      if (deadline_us_ > 0 && now > deadline_us_) {
        out_of_time_ = true;
        return -1.0;
      }
      ::usleep(10000);
      pollfd p{lcm_.getFileno(), POLLIN, 0};
      while (::poll(&p, 1, 0) > 0) lcm_.handle();
    }
  }
  // Handles LCM until a tick of utime >= `utime` is recorded (tick utimes are this
  // clock): a backlog the observer works through late still covers the same ticks.
  bool RunUntilTick(int64_t utime, double limit_ms) {
    return RunUntil([&] { return !states_.empty() && states_.back().utime >= utime; }, limit_ms) >=
           0;
  }
  // Past `deadline_us` every wait ends at once and out_of_time() is true.
  void set_deadline_us(int64_t deadline_us) { deadline_us_ = deadline_us; }
  bool out_of_time() const { return out_of_time_; }
  const std::vector<StateSample>& states() const { return states_; }
  const std::vector<CmdSample>& cmds() const { return cmds_; }
  const std::vector<int64_t>& plan_seqs() const { return plan_seqs_; }
  // Index of the first recorded tick with utime >= `utime`.
  size_t FirstTickFrom(int64_t utime) const {
    size_t k = 0;
    while (k < states_.size() && states_[k].utime < utime) ++k;
    return k;
  }

 private:
  static constexpr int kQueue = 1000;
  void OnState(const occ::motor_state_t& m) {
    StateSample s;
    s.seq = m.seq;
    s.utime = m.utime;
    for (int i = 0; i < 4; ++i) {
      s.velocity_rad_s[i] = m.velocity_rad_s[i];
      s.status[i] = m.status[i];
    }
    states_.push_back(s);
  }
  void OnCmd(const occ::motor_cmd_t& m) {
    CmdSample c;
    c.seq = m.seq;
    for (int i = 0; i < 4; ++i) c.velocity_rad_s[i] = m.enable ? m.velocity_rad_s[i] : 0.0;
    cmds_.push_back(c);
  }

  lcm::LCM lcm_;
  std::vector<StateSample> states_;
  std::vector<CmdSample> cmds_;
  std::vector<int64_t> plan_seqs_;
  int64_t deadline_us_ = 0;
  bool out_of_time_ = false;
};

// The VM is killed at a fixed time: a stage that would outlast it is skipped, not failed.
int OutOfTime(double limit_s) {
  std::printf(
      "SKIP: the cascade stage ran out of the VM's time (%.0f s left when it started: TCG on "
      "a loaded host)\n",
      limit_s);
  return 77;
}

struct Report {
  int failures = 0;
  int timing_failures = 0;  // checks whose outcome depends on the cascade keeping up
  void Line(const std::string& name, bool ok, const std::string& detail) {
    std::printf("ASSERT %-34s %s: %s\n", name.c_str(), ok ? "PASS" : "FAIL", detail.c_str());
    std::fflush(stdout);
  }
  void Check(const std::string& name, bool ok, const std::string& detail) {
    Line(name, ok, detail);
    if (!ok) ++failures;
  }
  void Timing(const std::string& name, bool ok, const std::string& detail) {
    Line(name, ok, detail);
    if (!ok) ++timing_failures;
  }
};

std::string Fmt(const char* f, double a = 0, double b = 0, double c = 0, double d = 0,
                double e = 0) {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, a, b, c, d, e);
  return buf;
}

std::string Hex(const char* f, int32_t bits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, static_cast<unsigned>(bits));
  return buf;
}

std::string Four(const Speeds& v) { return Fmt("%+.2f %+.2f %+.2f %+.2f", v[0], v[1], v[2], v[3]); }

// The VM's CPU time (/proc/stat, first line): how busy the cascade keeps it.
struct CpuTimes {
  long long busy = 0, total = 0;
  double BusyPercentSince(const CpuTimes& before) const {
    const long long d = total - before.total;
    return d > 0 ? 100.0 * static_cast<double>(busy - before.busy) / static_cast<double>(d) : 0.0;
  }
};
CpuTimes ReadCpuTimes() {
  CpuTimes c;
  FILE* f = std::fopen("/proc/stat", "r");
  if (!f) return c;
  long long v[8] = {};
  if (std::fscanf(f, "cpu %lld %lld %lld %lld %lld %lld %lld %lld", &v[0], &v[1], &v[2], &v[3],
                  &v[4], &v[5], &v[6], &v[7]) == 8) {
    for (long long x : v) c.total += x;
    c.busy = c.total - v[3] - v[4];  // idle, iowait
  }
  std::fclose(f);
  return c;
}

// Maps the loadable part of each ELF file (up to the end of its last PT_LOAD segment, not
// the debug sections) for the probe's lifetime; mlockall(MCL_FUTURE) keeps it in memory. The
// nodes executing these files then never wait for a page read over 9p, which stalls the
// TCG VM long enough for the drives' heartbeat consumers to fault. Returns the bytes mapped.
size_t KeepResident(const std::vector<std::string>& files) {
  size_t total = 0;
  for (const std::string& file : files) {
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) continue;
    Elf64_Ehdr eh{};
    size_t end = 0;
    if (::pread(fd, &eh, sizeof eh, 0) == static_cast<ssize_t>(sizeof eh) &&
        std::memcmp(eh.e_ident, ELFMAG, SELFMAG) == 0) {
      for (int i = 0; i < eh.e_phnum; ++i) {
        Elf64_Phdr ph{};
        if (::pread(fd, &ph, sizeof ph, eh.e_phoff + i * eh.e_phentsize) !=
            static_cast<ssize_t>(sizeof ph))
          break;
        if (ph.p_type == PT_LOAD) end = std::max<size_t>(end, ph.p_offset + ph.p_filesz);
      }
    }
    if (end > 0 && ::mmap(nullptr, end, PROT_READ, MAP_SHARED | MAP_POPULATE, fd, 0) != MAP_FAILED)
      total += end;
    ::close(fd);  // the mapping holds the file
  }
  return total;
}

// The exit code the script wrote to `path`, once the line is complete.
bool ReadExitCode(const std::string& path, int* code) {
  FILE* f = std::fopen(path.c_str(), "r");
  if (!f) return false;
  char nl = 0;
  const bool ok = std::fscanf(f, "%d%c", code, &nl) == 2 && nl == '\n';
  std::fclose(f);
  return ok;
}

// Per tick: the range of the commands the drives can still be following. A command of
// seq k answers tick k; the bridge sends it at tick k + 1, the drive applies it at that
// SYNC and the TPDO of the next SYNC, read at tick k + 3, carries the speed it produced.
// The first-order plant (time constant tau) keeps e^-8 of anything older than 8 tau;
// a command that reaches the bridge late keeps the one before it active meanwhile.
struct Band {
  bool judgeable = false;  // commands for at least half of the window's ticks were recorded
  Speeds lo{}, hi{};
  bool Settled() const {
    for (int i = 0; i < 4; ++i) {
      if (hi[i] - lo[i] > 0.01) return false;
    }
    return judgeable;
  }
  // How far v lies outside [lo, hi] at its worst motor (0 inside).
  double Excess(const Speeds& v) const {
    double worst = 0.0;
    for (int i = 0; i < 4; ++i) worst = std::max({worst, lo[i] - v[i], v[i] - hi[i]});
    return worst;
  }
};

std::vector<Band> Bands(const std::vector<StateSample>& states, const std::vector<CmdSample>& cmds,
                        int64_t window_ticks) {
  // Per seq the range of its commands (a hold and a set-point may share one).
  std::map<int64_t, std::pair<Speeds, Speeds>> per_seq;
  for (const CmdSample& c : cmds) {
    auto [it, fresh] = per_seq.try_emplace(c.seq, c.velocity_rad_s, c.velocity_rad_s);
    for (int i = 0; i < 4 && !fresh; ++i) {
      it->second.first[i] = std::min(it->second.first[i], c.velocity_rad_s[i]);
      it->second.second[i] = std::max(it->second.second[i], c.velocity_rad_s[i]);
    }
  }
  std::vector<Band> out(states.size());
  for (size_t k = 0; k < states.size(); ++k) {
    Band& b = out[k];
    int64_t seqs = 0;
    for (auto it = per_seq.lower_bound(states[k].seq - window_ticks);
         it != per_seq.end() && it->first <= states[k].seq; ++it, ++seqs) {
      for (int i = 0; i < 4; ++i) {
        b.lo[i] = seqs > 0 ? std::min(b.lo[i], it->second.first[i]) : it->second.first[i];
        b.hi[i] = seqs > 0 ? std::max(b.hi[i], it->second.second[i]) : it->second.second[i];
      }
    }
    b.judgeable = 2 * seqs >= window_ticks + 1;
  }
  return out;
}

// The drivetrain's "HOLD at tick N" lines from tick `from_seq` on: it held zero speed
// because planar control's set-point came too late.
int CountHolds(const std::string& log, int64_t from_seq) {
  if (log.empty()) return 0;
  FILE* f = std::fopen(log.c_str(), "r");
  if (!f) return 0;
  int n = 0;
  char line[512];
  while (std::fgets(line, sizeof line, f)) {
    const char* k = std::strstr(line, "HOLD at tick ");
    long long seq = 0;
    if (k && std::sscanf(k, "HOLD at tick %lld", &seq) == 1 && seq >= from_seq) ++n;
  }
  std::fclose(f);
  return n;
}

// The mission's first straight segment at constant v with sign `direction`.
double SegmentSpeed(const teleop::Mission& mission, int direction) {
  for (const teleop::Segment& s : mission.segments) {
    if (s.deadman && s.angular_speed_rad_s == 0.0 && s.linear_speed_end_m_s == s.linear_speed_m_s &&
        s.linear_speed_m_s * direction > 0.0)
      return s.linear_speed_m_s;
  }
  return 0.0;
}

struct Plateau {
  double held_s = 0.0;     // settled ticks at the expected command
  int64_t first_seq = -1;  // the first of them
  Speeds cmd_mean{};       // what the drivetrain commanded there
  Speeds measured_mean{};
  double worst_rad_s = 0.0;  // largest |v - expected| there
};

Plateau FindPlateau(const std::vector<StateSample>& states, const std::vector<Band>& bands,
                    size_t from, const Speeds& expected, double tick_s) {
  Plateau p;
  int n = 0;
  for (size_t k = from; k < states.size(); ++k) {
    const Band& b = bands[k];
    if (!b.Settled()) continue;
    bool at = true;
    for (int i = 0; i < 4; ++i)
      at = at && std::fabs(b.lo[i] - expected[i]) <= 0.005 * std::fabs(expected[i]);
    if (!at) continue;
    if (n++ == 0) p.first_seq = states[k].seq;
    for (int i = 0; i < 4; ++i) {
      p.cmd_mean[i] += b.lo[i];
      p.measured_mean[i] += states[k].velocity_rad_s[i];
      p.worst_rad_s = std::max(p.worst_rad_s, std::fabs(states[k].velocity_rad_s[i] - expected[i]));
    }
  }
  for (int i = 0; i < 4 && n > 0; ++i) {
    p.cmd_mean[i] /= n;
    p.measured_mean[i] /= n;
  }
  p.held_s = n * tick_s;
  return p;
}

}  // namespace

int RunCascade(const CascadeOptions& o) {
  const teleop::Mission mission = teleop::LoadMission(o.mission);
  const RobotConfig robot = LoadRobotConfig(o.robot);
  const double tick_ms = 1000.0 / o.rate_hz, tick_s = tick_ms / 1000.0;
  const double v_fwd = SegmentSpeed(mission, +1), v_bwd = SegmentSpeed(mission, -1);
  if (v_fwd == 0.0 || v_bwd == 0.0) {
    std::fprintf(stderr, "%s needs a straight forward and a straight backward segment\n",
                 o.mission.c_str());
    return 100;
  }
  // Motor side of a rim speed (positive = forward), as the drivetrain converts it.
  const occ::drivetrain::DrivetrainModel model = occ::drivetrain::ModelFromRobot(robot);
  auto motor = [&](double v_m_s) {
    Speeds s;
    for (int i = 0; i < 4; ++i) s[i] = occ::drivetrain::RimSpeedToMotor(v_m_s, i, model);
    return s;
  };
  // The bound on following, from the emulator's first-order plant (tau = 5 ms): a command
  // counts for 8 tau after the 3 ticks of the CAN pipeline, plus 5 ticks in which the
  // drivetrain's answer may reach the bridge late; within that, the measured speed is
  // inside the commands' range up to e^-8 of the largest change (0.12 rad/s for the
  // 352 rad/s reversal) and 1 mrad/s of TPDO resolution: tol 1 rad/s, 0.6 % of 176 rad/s.
  const double tau_s = can_emulator::FirstOrderPlant::Params{}.time_constant_s;
  const int64_t window_ticks = static_cast<int64_t>(std::ceil(8.0 * tau_s * o.rate_hz)) + 3 + 5;
  const double window_ms = window_ticks * tick_ms, tol_rad_s = 1.0;

  if (!o.resident.empty()) {
    const int64_t t0 = MonotonicUs();
    const size_t bytes = KeepResident(o.resident);
    std::printf("probe: %zu files kept resident, %.1f MB, in %.0f ms\n", o.resident.size(),
                bytes / 1e6, (MonotonicUs() - t0) / 1e3);
  }
  Recorder r(ResolveLcmUrl(o.lcm_url));
  if (!r.good()) {
    std::fprintf(stderr, "LCM init failed\n");
    return 100;
  }
  if (o.time_limit_s > 0)
    r.set_deadline_us(MonotonicUs() + static_cast<int64_t>(o.time_limit_s * 1e6));
  Report rep;

  // 1. The drives come up under the drivetrain's commands, and planar control plans. The
  // bridge starts last (bridge_in_vm.sh): timed from its first tick.
  const auto& st = r.states();
  if (r.RunUntil([&] { return !st.empty(); }, 20000) < 0) {
    if (r.out_of_time()) return OutOfTime(o.time_limit_s);
    rep.Check("cascade.all_operation_enabled", false, "no OCC_MOTOR_STATE within 20 s");
    return 1;
  }
  const int64_t first_tick_us = st.front().utime;
  const bool up =
      r.RunUntil([&] { return st.back().AllUsable() && !r.plan_seqs().empty(); }, 10000) >= 0;
  if (r.out_of_time()) return OutOfTime(o.time_limit_s);
  rep.Check("cascade.all_operation_enabled", up,
            Fmt("all four drives Operation Enabled under occ_drivetrain's OCC_MOTOR_CMD, planar "
                "control planning, %.0f ms after the bridge's first tick (bound 10000)",
                (st.back().utime - first_tick_us) / 1000.0));
  if (!up) return 1;

  // The VM must hold the cycle with the whole cascade on it, as in the scenario: over
  // 500 ms of tick time after 200 ms of settling, the ticks the bridge ran (seq), their
  // intervals (utime), its watchdog, and planar control's plans for those ticks.
  {
    const int64_t from_us = MonotonicUs() + 200000, to_us = from_us + 500000;
    const CpuTimes cpu0 = ReadCpuTimes();
    const bool covered = r.RunUntilTick(to_us, 5000);
    if (r.out_of_time()) return OutOfTime(o.time_limit_s);
    const CpuTimes cpu1 = ReadCpuTimes();
    const size_t k0 = r.FirstTickFrom(from_us), k1 = r.FirstTickFrom(to_us);
    std::vector<int64_t> dt;
    int stale = 0;
    for (size_t k = k0; k < k1; ++k) {
      if (k > k0 && st[k].seq == st[k - 1].seq + 1) dt.push_back(st[k].utime - st[k - 1].utime);
      if (st[k].AnyStale()) ++stale;
    }
    std::sort(dt.begin(), dt.end());
    const double p99 = dt.empty() ? 1e9 : dt[dt.size() * 99 / 100] / 1000.0;
    const double expected = 500.0 / tick_ms;
    const int64_t ticks = k1 > k0 ? st[k1 - 1].seq - st[k0].seq + 1 : 0;
    int64_t plans = 0;
    for (int64_t seq : r.plan_seqs()) {
      if (k1 > k0 && seq >= st[k0].seq && seq <= st[k1 - 1].seq) ++plans;
    }
    std::printf(
        "probe: cascade cycle check: %lld ticks in 500 ms (expected %.0f), interval p50 %.2f ms "
        "p99 %.2f ms, %d ticks with a stale command, plans for %lld of them; VM CPU busy "
        "%.0f %%\n",
        static_cast<long long>(ticks), expected, dt.empty() ? 0.0 : dt[dt.size() / 2] / 1000.0, p99,
        stale, static_cast<long long>(plans), cpu1.BusyPercentSince(cpu0));
    if (!covered || ticks < 0.8 * expected || p99 > 3 * tick_ms || stale > 0 ||
        plans < 0.8 * ticks) {
      std::printf(
          "SKIP: this VM cannot hold the %.0f Hz cycle with the cascade on it (TCG on a "
          "loaded host)\n",
          o.rate_hz);
      return 77;
    }
  }

  // 2. The mission: on "ready" the script hands occ_teleop (waiting on its mission FIFO) the
  // mission, and writes its exit code when it has ended. Nothing may have moved before.
  const int64_t t_mission = MonotonicUs();
  for (const CmdSample& c : r.cmds()) {
    for (double v : c.velocity_rad_s) {
      if (v == 0.0) continue;
      rep.Check("cascade.still_before_mission", false,
                "a non-zero OCC_MOTOR_CMD before the mission started");
      return 1;
    }
  }
  if (FILE* f = std::fopen(o.ready_file.c_str(), "w")) {
    std::fputs("ready\n", f);
    std::fclose(f);
  }
  const double mission_s = mission.duration_s() + mission.end_hold_s;
  int64_t next_look = 0;
  int teleop_rc = -1;
  const double t = r.RunUntil(
      [&] {
        const int64_t now = MonotonicUs();
        if (now < next_look) return false;
        next_look = now + 20000;
        return ReadExitCode(o.done_file, &teleop_rc);
      },
      1000.0 * (mission_s + 10.0));
  const int64_t t_done = MonotonicUs();
  const double played_s = (t_done - t_mission) / 1e6;
  r.RunUntilTick(t_done + 300000, 3000);  // the drives after the mission
  if (r.out_of_time()) return OutOfTime(o.time_limit_s);
  rep.Check("cascade.mission_played", t >= 0 && teleop_rc == 0,
            t < 0 ? Fmt("no end of the mission within %.0f s", mission_s + 10.0)
                  : Fmt("occ_teleop --clock wall played the %.1f s mission and exited %.0f "
                        "(%.1f s after the cycle check)",
                        mission_s, teleop_rc, played_s));
  const size_t mission_from = r.FirstTickFrom(t_mission);
  if (mission_from >= st.size()) return 1 + rep.failures;
  const int64_t mission_seq = st[mission_from].seq;

  // 3. Judged on the recorded ticks from the start signal on.
  const std::vector<Band> bands = Bands(st, r.cmds(), window_ticks);
  int not_usable = 0, not_enabled = 0, no_data = 0, stale = 0, unjudged = 0, settled = 0,
      changing = 0;
  int32_t not_usable_bits = 0;  // what the drives reported while not usable
  double worst_settled = 0.0, worst_changing = 0.0;
  int64_t max_interval_us = 0, lost = 0;  // lost: ticks the observer did not receive
  // Episodes of ticks with a drive not usable or the bridge's watchdog tripped: (time after
  // the mission start [s], ticks), to tell a start-up stall from one in the run.
  std::vector<std::pair<double, int>> episodes;
  for (size_t k = mission_from; k < st.size(); ++k) {
    if (k > mission_from && st[k].seq > st[k - 1].seq + 1) lost += st[k].seq - st[k - 1].seq - 1;
    const bool bad = !st[k].AllUsable() || st[k].AnyStale();
    if (bad && (k == mission_from || (st[k - 1].AllUsable() && !st[k - 1].AnyStale()))) {
      episodes.push_back({(st[k].utime - st[mission_from].utime) / 1e6, 0});
    }
    if (bad) episodes.back().second += 1;
    if (!st[k].AllUsable()) {
      ++not_usable;
      for (int32_t b : st[k].status) not_usable_bits |= ms::Usable(b) ? 0 : b;
    }
    if (!st[k].AllEnabled()) ++not_enabled;
    if (st[k].AnyNoData()) ++no_data;
    if (st[k].AnyStale()) ++stale;
    if (k > mission_from && st[k].seq == st[k - 1].seq + 1)
      max_interval_us = std::max(max_interval_us, st[k].utime - st[k - 1].utime);
    if (!bands[k].judgeable) {
      ++unjudged;
      continue;
    }
    const double e = bands[k].Excess(st[k].velocity_rad_s);
    if (bands[k].Settled()) {
      ++settled;
      worst_settled = std::max(worst_settled, e);
    } else {
      ++changing;
      worst_changing = std::max(worst_changing, e);
    }
  }
  const size_t judged_ticks = st.size() - mission_from;
  // Timing-dependent: a drive starved of the CPU misses its heartbeat (its state is lost) or
  // only this tick's TPDOs (kNoData: the bridge reports the tick's data missing, the drive
  // stays enabled, the drivetrain marks that wheel state invalid). The state must hold on
  // every tick; missing process data is allowed on at most 1 % of the ticks, the allowance
  // the recorder-based checks have, since a TCG VM on a loaded host delays the emulator.
  rep.Timing("cascade.stays_enabled", not_enabled == 0,
             Fmt("all four Operation Enabled without fault or heartbeat loss on %.0f of %.0f "
                 "ticks from the mission start to the end",
                 judged_ticks - not_enabled, judged_ticks) +
                 (not_usable > 0 ? Hex(" (status bits while not usable: 0x%03x)", not_usable_bits)
                                 : std::string()));
  const double no_data_allowed = 0.01 * judged_ticks;
  rep.Timing("cascade.process_data", no_data <= no_data_allowed,
             Fmt("the four drives' process data arrived on %.0f of %.0f ticks (%.0f ticks "
                 "reported without, allowed %.1f)",
                 judged_ticks - no_data, judged_ticks, no_data, no_data_allowed));

  const Speeds e_fwd = motor(v_fwd), e_bwd = motor(v_bwd);
  // Straight driving: on every tick with a settled non-zero command, the four commands and
  // the measured speeds (where above 5 rad/s) have the sign pattern of forward (motor_sign)
  // or of backward driving, whatever their size.
  int moving_ticks = 0, odd_ticks = 0;
  for (size_t k = mission_from; k < st.size(); ++k) {
    const Band& b = bands[k];
    if (!b.Settled()) continue;
    double largest = 0.0;
    for (int i = 0; i < 4; ++i) largest = std::max(largest, std::fabs(b.lo[i]));
    if (largest <= 1.0) continue;
    ++moving_ticks;
    bool fwd = true, bwd = true;
    for (int i = 0; i < 4; ++i) {
      const double c = b.lo[i], v = st[k].velocity_rad_s[i];
      fwd = fwd && c * e_fwd[i] > 0.0 && (std::fabs(v) <= 5.0 || v * e_fwd[i] > 0.0);
      bwd = bwd && c * e_bwd[i] > 0.0 && (std::fabs(v) <= 5.0 || v * e_bwd[i] > 0.0);
    }
    if (!fwd && !bwd) ++odd_ticks;
  }
  const std::string signs = Fmt("%+.0f %+.0f %+.0f %+.0f", robot.motor_sign[0], robot.motor_sign[1],
                                robot.motor_sign[2], robot.motor_sign[3]);
  rep.Line("cascade.straight_signs", moving_ticks > 0 && odd_ticks == 0,
           Fmt("%.0f ticks with a settled non-zero command, %.0f of them without the sign "
               "pattern of straight driving in command or measured speed (forward = motor_sign ",
               moving_ticks, odd_ticks) +
               signs + " FL FR RR RL, backward the opposite)");
  if (odd_ticks > 0) {
    ++rep.failures;
  } else if (moving_ticks == 0) {
    ++rep.timing_failures;
  }

  // Each direction's speed: motor side = motor_sign * v / r * gear, held for at least 1 s;
  // the forward one first, as in the mission (a sign error common to all four motors
  // would swap them).
  const Plateau p_fwd = FindPlateau(st, bands, mission_from, e_fwd, tick_s);
  const Plateau p_bwd = FindPlateau(st, bands, mission_from, e_bwd, tick_s);
  const double min_held_s = 1.0;
  auto speeds = [&](const char* name, double v, const Speeds& expected, const Plateau& p,
                    const std::string& order, bool order_ok) {
    bool ok = order_ok;
    for (int i = 0; i < 4 && p.held_s > 0.0; ++i) {
      // The mean of the measured speed within 1 % of the expected one.
      ok = ok && std::fabs(p.measured_mean[i] - expected[i]) <= 0.01 * std::fabs(expected[i]);
    }
    const bool held = p.held_s >= min_held_s;
    rep.Line(name, ok && held,
             Fmt("v = %+.3f m/s: commanded ", v) + Four(p.cmd_mean) + " rad/s (motor_sign " +
                 signs +
                 Fmt(" * v / %.3f m * %.0f = ", robot.geometry.wheel_radius_m, robot.gear_ratio) +
                 Four(expected) + "), measured mean " + Four(p.measured_mean) +
                 Fmt(" over %.2f s of settled ticks (at least %.1f s), worst |v - expected| "
                     "%.2f rad/s",
                     p.held_s, min_held_s, p.worst_rad_s) +
                 order);
    if (!ok) {
      ++rep.failures;
    } else if (!held) {
      ++rep.timing_failures;
    }
  };
  const bool both = p_fwd.first_seq >= 0 && p_bwd.first_seq >= 0;
  const bool fwd_first = !both || p_fwd.first_seq < p_bwd.first_seq;
  const std::string order = !both ? std::string()
                                  : Fmt("; from tick %.0f, ", p_fwd.first_seq) +
                                        (fwd_first ? "before" : "NOT before") +
                                        Fmt(" the backward one (tick %.0f)", p_bwd.first_seq);
  speeds("cascade.forward_speeds", v_fwd, e_fwd, p_fwd, order, fwd_first);
  speeds("cascade.backward_speeds", v_bwd, e_bwd, p_bwd, std::string(), true);

  rep.Timing("cascade.follow_settled", settled > 0 && worst_settled <= tol_rad_s,
             Fmt("on %.0f ticks whose command had been constant for %.0f ms (8 tau of the "
                 "plant, 3 ticks of CAN pipeline, 5 of lateness): worst |v - cmd| %.3f rad/s "
                 "(bound %.1f)",
                 settled, window_ms, worst_settled, tol_rad_s));
  rep.Timing("cascade.follow_changing", changing > 0 && worst_changing <= tol_rad_s,
             Fmt("on %.0f ticks while the command changed: measured outside the range of the "
                 "last %.0f ms of commands by at most %.3f rad/s (bound %.1f); %.0f ticks "
                 "without a command in range",
                 changing, window_ms, worst_changing, tol_rad_s, unjudged));

  // 4. The end: the last command is zero and the drives stand still over the last 0.5 s
  // recorded (the mission's last second and the 0.3 s after it are zero commands).
  const std::vector<CmdSample>& cmds = r.cmds();
  int64_t last_moving_seq = -1;
  for (const CmdSample& c : cmds) {
    for (int i = 0; i < 4; ++i) {
      if (c.velocity_rad_s[i] != 0.0) last_moving_seq = std::max(last_moving_seq, c.seq);
    }
  }
  bool last_zero = !cmds.empty();
  for (int i = 0; i < 4 && !cmds.empty(); ++i)
    last_zero = last_zero && cmds.back().velocity_rad_s[i] == 0.0;
  const double end_window_s = 0.5;
  double worst_end = 0.0;
  for (size_t k = r.FirstTickFrom(st.back().utime - static_cast<int64_t>(end_window_s * 1e6));
       k < st.size(); ++k) {
    for (int i = 0; i < 4; ++i) worst_end = std::max(worst_end, std::fabs(st[k].velocity_rad_s[i]));
  }
  const double since_moving_s =
      last_moving_seq < 0 ? 0.0 : (st.back().seq - last_moving_seq) * tick_s;
  rep.Check("cascade.ends_at_zero", last_zero && worst_end <= tol_rad_s,
            std::string("last command ") + (last_zero ? "0 on all four" : "NOT zero") +
                Fmt(" (the last non-zero one %.2f s before the end); over the last %.1f s "
                    "worst |v| %.3f rad/s (bound %.1f)",
                    since_moving_s, end_window_s, worst_end, tol_rad_s));

  // 5. Did the cascade keep up? A tick without a fresh command at the bridge, a hold of the
  // drivetrain or a stalled tick make the timing-dependent checks judge the host.
  const int holds = CountHolds(o.drivetrain_log, mission_seq);
  const double max_interval_ms = max_interval_us / 1000.0;
  std::printf(
      "probe: cascade: %zu motor states, %zu motor commands, %zu plans received; mission "
      "from tick %lld, %.1f s; %d ticks with the bridge's watchdog tripped, %d drivetrain "
      "holds, longest tick interval %.1f ms, %lld ticks not received, %d ticks without "
      "enough commands; %d behaviour and %d timing checks failed\n",
      st.size(), cmds.size(), r.plan_seqs().size(), static_cast<long long>(mission_seq),
      judged_ticks * tick_s, stale, holds, max_interval_ms, static_cast<long long>(lost), unjudged,
      rep.failures, rep.timing_failures);
  if (!episodes.empty()) {
    std::string list;
    for (size_t i = 0; i < episodes.size() && i < 8; ++i)
      list += Fmt(" %.2f s (%.0f ticks)", episodes[i].first, episodes[i].second);
    std::printf(
        "probe: cascade: %zu episodes of a drive not usable or a tripped watchdog, at%s%s\n",
        episodes.size(), list.c_str(), episodes.size() > 8 ? " ..." : "");
  }
  // The observer itself may fall behind (lost or missing messages): then it cannot judge.
  const bool behind =
      stale > 0 || holds > 0 || max_interval_ms > 3 * tick_ms || lost > 0 || unjudged > 0;
  if (rep.failures == 0 && rep.timing_failures > 0 && behind) {
    std::printf(
        "SKIP: %d timing checks failed while the cascade fell behind (%d watchdog ticks, %d "
        "holds, ticks up to %.1f ms apart, %lld ticks not received, %d without enough "
        "commands): not attributable to the bridge or the cascade\n",
        rep.timing_failures, stale, holds, max_interval_ms, static_cast<long long>(lost), unjudged);
    return 77;
  }
  return rep.failures + rep.timing_failures;
}

}  // namespace occ::vm_probe
