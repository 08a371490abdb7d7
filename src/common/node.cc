#include "common/node.h"

#include <poll.h>
#include <signal.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <fstream>

namespace occ {
namespace {

std::atomic<bool> g_stop{false};

void OnSignal(int) { g_stop.store(true); }

}  // namespace

std::string ResolveLcmUrl(const std::string& flag) {
  if (!flag.empty()) return flag;
  const char* env = std::getenv("LCM_DEFAULT_URL");
  if (env != nullptr && env[0] != '\0') return env;
  return kDefaultLcmUrl;
}

occ::health_t ToLcm(const std::string& node, const HealthCounters& c, int64_t utime) {
  occ::health_t h;
  h.utime = utime;
  h.node = node;
  h.ready = c.ready;
  h.state = c.state;
  h.received = c.received;
  h.rejected = c.rejected;
  h.stale = c.stale;
  h.dropped = c.dropped;
  h.last_seq = c.last_seq;
  h.step_time_us = c.step_time_us;
  h.max_step_time_us = c.max_step_time_us;
  return h;
}

int64_t MonotonicUs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

int64_t WallUs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

std::atomic<bool>& InstallStopSignals() {
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return g_stop;
}

int RunNode(lcm::LCM& lcm, const HealthCounters& counters, const RunOptions& options) {
  std::atomic<bool>& stop = InstallStopSignals();
  const int64_t period_us = options.health_period.count() * 1000;
  int64_t next_health_us = MonotonicUs();
  const int fd = lcm.getFileno();
  while (!stop.load()) {
    if (options.keep_going && !options.keep_going()) break;
    const int64_t now = MonotonicUs();
    if (options.on_wall) options.on_wall(now);
    if (now >= next_health_us) {
      if (options.publish_health) {
        options.publish_health();
      } else {
        const occ::health_t h = ToLcm(options.node_name, counters, WallUs());
        lcm.publish(channel::kHealth, &h);
      }
      next_health_us = now + period_us;
      if (options.on_idle) options.on_idle();
    }
    int wait_ms = static_cast<int>(std::max<int64_t>(0, (next_health_us - now) / 1000));
    const int64_t deadline = options.deadline_us ? options.deadline_us() : -1;
    if (deadline >= 0) {
      // Rounded up, so that a deadline is not polled for in a busy loop.
      wait_ms =
          std::min(wait_ms, static_cast<int>(std::max<int64_t>(0, (deadline - now + 999) / 1000)));
    }
    pollfd pfd{fd, POLLIN, 0};
    const int ready = poll(&pfd, 1, wait_ms);
    if (ready > 0) {
      if (lcm.handle() != 0) return 1;
      // Drain whatever else is queued without waiting, the wall-clock deadline between.
      while (true) {
        if (options.on_wall) options.on_wall(MonotonicUs());
        const int handled = lcm.handleTimeout(0);
        if (handled < 0) return 1;
        if (handled == 0) break;
      }
    }
  }
  return 0;
}

bool Throttle::Allow(int64_t* suppressed) {
  const int64_t now = MonotonicUs();
  if (last_us_ >= 0 && now - last_us_ < period_.count() * 1000) {
    ++suppressed_;
    return false;
  }
  if (suppressed != nullptr) *suppressed = suppressed_;
  suppressed_ = 0;
  last_us_ = now;
  return true;
}

bool InPrivateNetwork() {
  // /proc/self/net/dev lists the interfaces of this process's network namespace
  // (/sys/class/net would show the namespace sysfs was mounted in).
  std::ifstream in("/proc/self/net/dev");
  if (!in) return false;
  std::string line;
  int interfaces = 0;
  bool only_lo = true;
  while (std::getline(in, line)) {
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;  // the two header lines
    std::string name = line.substr(0, colon);
    name.erase(0, name.find_first_not_of(' '));
    ++interfaces;
    if (name != "lo") only_lo = false;
  }
  return interfaces > 0 && only_lo;
}

}  // namespace occ
