#include "bench/pipeline.h"

#include <poll.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <stdexcept>

#include "bench/children.h"
#include "common/motor_status.h"
#include "common/node.h"
#include "occ/feedforward_status_t.hpp"
#include "occ/motor_cmd_t.hpp"
#include "occ/motor_state_t.hpp"
#include "occ/obstacle_t.hpp"
#include "occ/teleop_t.hpp"

namespace occ::bench {

namespace {

// Two groups and ports: the idle chain's sockets never see the active chain's traffic.
constexpr const char* kPipelineUrl = "udpm://239.255.76.67:7667?ttl=0";
constexpr const char* kRelayUrl = "udpm://239.255.76.68:7668?ttl=0";
constexpr int kTeleopEveryTicks = 10;
constexpr int kAnnounceGapTicks = 100;  // let an announcement take effect first
constexpr int64_t kDrainNs = 20'000'000;

int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Send times by tick seq (a ring: answers come within a block).
class Ledger {
 public:
  void Sent(int64_t seq, int64_t ns, bool measured) {
    Entry& e = ring_[Slot(seq)];
    e = {seq, ns, measured, false};
    if (measured) ++measured_;
  }
  void Answered(int64_t seq, int64_t ns) {
    ++answers_;
    Entry& e = ring_[Slot(seq)];
    if (e.seq != seq || e.answered) return;
    e.answered = true;
    if (e.measured) latencies_us_.push_back(1e-3 * static_cast<double>(ns - e.sent_ns));
  }
  bool Measured(int64_t seq) const {
    const Entry& e = ring_[Slot(seq)];
    return e.seq == seq && e.measured;
  }
  // Ticks of the block without an answer are lost; later answers no longer count.
  void CloseBlock() {
    for (Entry& e : ring_) {
      if (e.measured && !e.answered) ++lost_;
      e.measured = false;
    }
  }
  int64_t answers() const { return answers_; }
  ChainResult Result() const {
    ChainResult r;
    r.latency_us = Summarize(latencies_us_);
    r.measured = measured_;
    r.lost = lost_;
    return r;
  }
  void Reset() {
    latencies_us_.clear();
    measured_ = lost_ = 0;
  }

 private:
  struct Entry {
    int64_t seq = -1;
    int64_t sent_ns = 0;
    bool measured = false;
    bool answered = false;
  };
  static size_t Slot(int64_t seq) { return static_cast<size_t>(seq) % kSize; }
  static constexpr size_t kSize = 8192;
  std::array<Entry, kSize> ring_{};
  std::vector<double> latencies_us_;
  int64_t measured_ = 0, lost_ = 0, answers_ = 0;
};

class Chain {
 public:
  Chain(std::string name, const std::string& url) : name_(std::move(name)), lcm_(url) {
    if (!lcm_.good()) throw std::runtime_error("cannot open LCM at " + url);
  }
  virtual ~Chain() = default;
  Chain(const Chain&) = delete;
  Chain& operator=(const Chain&) = delete;

  // Publishes the tick `seq` (clock `utime`) and records its send time.
  virtual void Tick(int64_t seq, int64_t utime, double dt_s, bool measured) = 0;
  // Between two ticks: side traffic (operator, announcements).
  virtual void Between(int64_t /*seq*/) {}
  virtual void ResetCounts() { ledger_.Reset(); }

  // Handles messages until the monotonic time `deadline_ns`.
  void HandleUntil(int64_t deadline_ns) {
    const int fd = lcm_.getFileno();
    for (int64_t now = NowNs(); now < deadline_ns; now = NowNs()) {
      const int64_t wait = deadline_ns - now;
      const timespec ts{static_cast<time_t>(wait / 1'000'000'000),
                        static_cast<long>(wait % 1'000'000'000)};
      pollfd pfd{fd, POLLIN, 0};
      if (ppoll(&pfd, 1, &ts, nullptr) > 0) Drain();
    }
  }
  void Drain() {
    while (lcm_.handleTimeout(0) > 0) {
    }
  }
  void CheckAlive() {
    const std::vector<std::string> gone = children_.Exited();
    if (!gone.empty()) {
      throw std::runtime_error(name_ + " chain: " + gone.front() + " died; see its log");
    }
  }

  const std::string& name() const { return name_; }
  Ledger& ledger() { return ledger_; }
  ChildGroup& children() { return children_; }

 protected:
  std::string name_;
  lcm::LCM lcm_;
  Ledger ledger_;
  ChildGroup children_;
  int64_t utime_ = 0;
};

occ::motor_state_t MotorState(int64_t seq, int64_t utime, const std::array<double, 4>& position,
                              const std::array<double, 4>& velocity) {
  occ::motor_state_t m{};
  m.utime = utime;
  m.seq = seq;
  for (int i = 0; i < 4; ++i) {
    m.position_rad[i] = position[i];
    m.velocity_rad_s[i] = velocity[i];
    m.current_a[i] = 0.2;
    m.voltage_v[i] = 12.0;
    m.status[i] = motor_status::kOperationEnabled;
  }
  return m;
}

// The four control nodes; the tick source integrates the commanded motor speeds.
class PipelineChain : public Chain {
 public:
  PipelineChain(const PipelineOptions& o)
      : Chain("pipeline", kPipelineUrl), speed_m_s_(o.speed_m_s) {
    const std::string cfg = o.repo_dir + "/config/", robot = cfg + "robot.yaml";
    const std::string url = std::string("--lcm-url=") + kPipelineUrl;
    const auto spawn = [&](const std::string& name, std::vector<std::string> argv) {
      argv.insert(argv.begin(), o.bin_dir + "/occ_" + name);
      argv.push_back(url);
      children_.Spawn(name, argv, o.log_dir + "/" + name + ".log");
    };
    spawn("drivetrain", {"--robot", robot, "--config", cfg + "drivetrain.yaml",
                         "--setpoint-channel", channel::kWheelFb});
    spawn("planar_control", {"--robot", robot, "--config", cfg + "planar_control.yaml"});
    spawn("feedforward", {"--robot", robot, "--config", cfg + "feedforward.yaml", "--mode", "exact",
                          "--input", channel::kWheelPlan, "--output", channel::kWheelFf});
    spawn("feedback", {"--robot", robot, "--config", cfg + "feedback.yaml", "--mode", "default",
                       "--input", channel::kWheelFf, "--output", channel::kWheelFb});
    lcm_.subscribe(channel::kMotorCmd, &PipelineChain::OnCommand, this)->setQueueCapacity(64);
    lcm_.subscribe(channel::kFfStatus, &PipelineChain::OnFfStatus, this)->setQueueCapacity(64);
  }

  void Tick(int64_t seq, int64_t utime, double dt_s, bool measured) override {
    for (int i = 0; i < 4; ++i) position_[i] += velocity_[i] * dt_s;
    const occ::motor_state_t m = MotorState(seq, utime, position_, velocity_);
    utime_ = utime;
    ledger_.Sent(seq, NowNs(), measured);
    lcm_.publish(channel::kMotorState, &m);
  }

  void Between(int64_t seq) override {
    if (seq % kTeleopEveryTicks == 0) {
      occ::teleop_t t{};
      t.utime = WallUs();  // never a tick utime: planar control does not wait for it
      t.seq = teleop_seq_++;
      t.source = "bench";
      t.linear_speed_m_s = speed_m_s_;
      t.deadman = true;
      lcm_.publish(channel::kTeleop, &t);
    }
    const bool idle = ff_phase_ == "idle" || ff_phase_ == "aborted";
    if (idle && !ff_active_ && seq - last_announce_seq_ >= kAnnounceGapTicks) {
      occ::obstacle_t o{};
      o.utime = utime_;
      o.seq = announcements_++;
      o.source = "bench";
      o.kind = "concave";
      o.gamma_deg = 135.0;
      o.distance_m = 0.005;
      o.direction = 1;
      lcm_.publish(channel::kObstacle, &o);
      last_announce_seq_ = seq;
    }
  }

  void ResetCounts() override {
    Chain::ResetCounts();
    holds_ = crossing_ = 0;  // announcements: since the start
  }
  int64_t holds() const { return holds_; }
  int64_t crossing() const { return crossing_; }
  int64_t announcements() const { return announcements_; }

 private:
  void OnCommand(const lcm::ReceiveBuffer*, const std::string&, const occ::motor_cmd_t* m) {
    const int64_t now = NowNs();
    for (int i = 0; i < 4; ++i) velocity_[i] = m->velocity_rad_s[i];
    // A hold (the drivetrain's zero command while no set-point is fresh) is not the
    // cascade's answer: that one follows with the same seq.
    if (!m->enable) {
      if (ledger_.Measured(m->seq)) ++holds_;
      return;
    }
    ledger_.Answered(m->seq, now);
  }
  void OnFfStatus(const lcm::ReceiveBuffer*, const std::string&,
                  const occ::feedforward_status_t* s) {
    ff_active_ = s->active;
    ff_phase_ = s->phase;
    if (s->active && ledger_.Measured(s->seq)) ++crossing_;
  }

  double speed_m_s_;
  std::array<double, 4> position_{}, velocity_{};
  int64_t teleop_seq_ = 0, announcements_ = 0, last_announce_seq_ = -kAnnounceGapTicks;
  int64_t holds_ = 0, crossing_ = 0;
  bool ff_active_ = false;
  std::string ff_phase_;
};

// Relays that re-publish the bytes; the last hop comes back to the tick source.
class RelayChain : public Chain {
 public:
  explicit RelayChain(const PipelineOptions& o) : Chain("relay", kRelayUrl) {
    const std::string url = std::string("--lcm-url=") + kRelayUrl;
    const std::string relay = o.bin_dir + "/occ_bench_relay";
    // Relay A has two hops, as the drivetrain has.
    const std::vector<std::pair<std::string, std::vector<std::string>>> relays = {
        {"relay_a", {"--map", Hop(0) + "=" + Hop(1), "--map", Hop(4) + "=" + Hop(5)}},
        {"relay_b", {"--map", Hop(1) + "=" + Hop(2)}},
        {"relay_c", {"--map", Hop(2) + "=" + Hop(3)}},
        {"relay_d", {"--map", Hop(3) + "=" + Hop(4)}}};
    for (const auto& [name, maps] : relays) {
      std::vector<std::string> argv = {relay, url};
      argv.insert(argv.end(), maps.begin(), maps.end());
      children_.Spawn(name, argv, o.log_dir + "/" + name + ".log");
    }
    lcm_.subscribe(Hop(5), &RelayChain::OnAnswer, this)->setQueueCapacity(64);
  }

  void Tick(int64_t seq, int64_t utime, double, bool measured) override {
    const occ::motor_state_t m = MotorState(seq, utime, {}, {});
    ledger_.Sent(seq, NowNs(), measured);
    lcm_.publish(Hop(0), &m);
  }

 private:
  static std::string Hop(int k) { return "OCC_BENCH_RELAY_" + std::to_string(k); }
  void OnAnswer(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    const int64_t now = NowNs();
    occ::motor_state_t m;
    if (m.decode(rbuf->data, 0, rbuf->data_size) < 0) return;
    ledger_.Answered(m.seq, now);
  }
};

struct ChainClock {
  int64_t seq = 0;
  int64_t utime = 0;
};

// `ticks` ticks at `rate_hz`, then a drain; the block's unanswered ticks are lost.
void RunBlock(Chain* chain, ChainClock* clock, int ticks, double rate_hz, bool measured) {
  const int64_t period_ns = static_cast<int64_t>(std::llround(1e9 / rate_hz));
  const int64_t period_us = period_ns / 1000;
  int64_t t = NowNs();
  for (int i = 0; i < ticks; ++i) {
    chain->HandleUntil(t);
    clock->utime += period_us;
    chain->Tick(clock->seq, clock->utime, 1e-6 * static_cast<double>(period_us), measured);
    chain->HandleUntil(t + period_ns / 2);
    chain->Between(clock->seq);
    ++clock->seq;
    t += period_ns;
    // Fell behind by more than a tick (a stall of this process): no burst to catch up.
    if (NowNs() > t + period_ns) t = NowNs();
  }
  chain->HandleUntil(NowNs() + kDrainNs);
  chain->ledger().CloseBlock();
  chain->CheckAlive();
}

// Ticks at 100 Hz until the chain has answered 20 of them (its processes are up).
void WaitReady(Chain* chain, ChainClock* clock, const std::string& log_dir) {
  const int64_t give_up = NowNs() + 20'000'000'000;
  const int64_t first = chain->ledger().answers();
  while (chain->ledger().answers() - first < 20) {
    if (NowNs() > give_up) {
      throw std::runtime_error(chain->name() + " chain gave no answers within 20 s; logs in " +
                               log_dir);
    }
    RunBlock(chain, clock, 10, 100.0, false);
  }
}

struct Usage {
  std::vector<int64_t> ticks;  // CPU ticks accumulated over the chain's blocks
  int64_t ns = 0;
};

std::vector<pid_t> Pids(Chain* chain) {
  std::vector<pid_t> pids;
  for (const Child& c : chain->children().children()) pids.push_back(c.pid);
  pids.push_back(getpid());  // the tick source
  return pids;
}

std::vector<int64_t> CpuTicks(const std::vector<pid_t>& pids) {
  std::vector<int64_t> out;
  for (pid_t p : pids) {
    const auto s = SampleProc(p);
    out.push_back(s ? s->cpu_ticks : 0);
  }
  return out;
}

std::vector<ProcessUsage> UsageOf(Chain* chain, const Usage& u) {
  std::vector<ProcessUsage> out;
  const std::vector<pid_t> pids = Pids(chain);
  for (size_t i = 0; i < pids.size(); ++i) {
    ProcessUsage p;
    p.chain = chain->name();
    p.name = i < chain->children().children().size() ? chain->children().children()[i].name
                                                     : "tick_source";
    p.cpu_percent = u.ns > 0 ? 100.0 * static_cast<double>(u.ticks[i]) / ClockTicksPerSecond() /
                                   (1e-9 * static_cast<double>(u.ns))
                             : 0.0;
    if (const auto s = SampleProc(pids[i])) {
      p.rss_kb = s->rss_kb;
      p.hwm_kb = s->hwm_kb;
    }
    out.push_back(p);
  }
  return out;
}

RateResult RunRate(const PipelineOptions& o, double rate_hz, PipelineChain* pipeline,
                   RelayChain* relay, ChainClock clocks[2]) {
  Chain* chains[2] = {pipeline, relay};
  for (int c = 0; c < 2; ++c) {
    RunBlock(chains[c], &clocks[c], static_cast<int>(o.warmup_s * rate_hz), rate_hz, false);
    chains[c]->ResetCounts();
  }
  Usage usage[2];
  int remaining[2] = {o.ticks, o.ticks};
  while (remaining[0] > 0 || remaining[1] > 0) {
    for (int c = 0; c < 2; ++c) {
      const int n = std::min(o.block_ticks, remaining[c]);
      if (n == 0) continue;
      chains[1 - c]->Drain();
      const std::vector<pid_t> pids = Pids(chains[c]);
      const std::vector<int64_t> before = CpuTicks(pids);
      const int64_t t0 = NowNs();
      RunBlock(chains[c], &clocks[c], n, rate_hz, true);
      const std::vector<int64_t> after = CpuTicks(pids);
      usage[c].ns += NowNs() - t0;
      usage[c].ticks.resize(pids.size());
      for (size_t i = 0; i < pids.size(); ++i) usage[c].ticks[i] += after[i] - before[i];
      remaining[c] -= n;
    }
  }
  RateResult r;
  r.rate_hz = rate_hz;
  r.pipeline = pipeline->ledger().Result();
  r.pipeline.holds = pipeline->holds();
  r.relay = relay->ledger().Result();
  if (r.relay.latency_us.p50 > 0) r.p50_ratio = r.pipeline.latency_us.p50 / r.relay.latency_us.p50;
  r.ff_crossing_fraction =
      r.pipeline.measured > 0 ? static_cast<double>(pipeline->crossing()) / r.pipeline.measured : 0;
  r.announcements = pipeline->announcements();
  if (std::abs(rate_hz - o.usage_rate_hz) < 1e-9) {
    r.usage = UsageOf(pipeline, usage[0]);
    for (const ProcessUsage& p : UsageOf(relay, usage[1])) r.usage.push_back(p);
  }
  return r;
}

}  // namespace

std::vector<RateResult> RunPipelineBench(const PipelineOptions& options) {
  prctl(PR_SET_TIMERSLACK, 1UL);  // wake-ups at the tick, not up to 50 µs later
  PipelineChain pipeline(options);
  RelayChain relay(options);
  ChainClock clocks[2];
  WaitReady(&pipeline, &clocks[0], options.log_dir);
  WaitReady(&relay, &clocks[1], options.log_dir);
  std::vector<RateResult> out;
  for (double rate : options.rates_hz)
    out.push_back(RunRate(options, rate, &pipeline, &relay, clocks));
  return out;
}

}  // namespace occ::bench
