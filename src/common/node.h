// What every OCC process shares: LCM URL resolution, subscriptions with an explicit
// queue, health reporting at 10 Hz, SIGINT/SIGTERM handling and a run loop.
//
// A node's main() parses flags, loads config, builds its library object and calls
// RunNode(); its handlers never throw (docs/STYLE.md 6): they count and fall back.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <string>

#include "occ/health_t.hpp"

namespace occ {

// Channel names (docs/DESIGN.md §3).
namespace channel {
inline constexpr const char* kTeleop = "OCC_TELEOP";
inline constexpr const char* kObstacle = "OCC_OBSTACLE";
inline constexpr const char* kMotorState = "OCC_MOTOR_STATE";
inline constexpr const char* kMotorCmd = "OCC_MOTOR_CMD";
inline constexpr const char* kWheelState = "OCC_WHEEL_STATE";
inline constexpr const char* kWheelPlan = "OCC_WHEEL_PLAN";
inline constexpr const char* kWheelFf = "OCC_WHEEL_FF";
inline constexpr const char* kWheelFb = "OCC_WHEEL_FB";
inline constexpr const char* kFfStatus = "OCC_FF_STATUS";
inline constexpr const char* kFbStatus = "OCC_FB_STATUS";
inline constexpr const char* kHealth = "OCC_HEALTH";
inline constexpr const char* kSimTruth = "OCC_SIM_TRUTH";
inline constexpr const char* kCanStatus = "OCC_CAN_STATUS";
inline constexpr const char* kEstop = "OCC_ESTOP";
}  // namespace channel

// Default used when neither --lcm-url nor LCM_DEFAULT_URL is set: loopback only
// (ttl=0), so an unconfigured node never puts traffic on a LAN.
inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

// `flag` if non-empty, else $LCM_DEFAULT_URL, else kDefaultLcmUrl.
std::string ResolveLcmUrl(const std::string& flag);

// True if this process sees no network interface other than lo (a private network
// namespace): its LCM traffic cannot reach a real robot (docs/DESIGN.md §4).
bool InPrivateNetwork();

// Queue capacity of control-channel subscriptions (docs/DESIGN.md §3/§4). LCM drops a message
// that arrives while its subscription's queue is full (the newest, not the oldest), so a
// queue of 1 lost 5-20 % of the ticks of the realtime robot graph on a busy 2-core machine
// whenever two came between two wake-ups of a stage. Every tick matters to the joins
// (common/tick_join.h), which handle a backlog in order in microseconds; 16 ticks (32 ms
// at 500 Hz) absorb a stall, and the stages' own age checks catch what is too old. A replay
// (tools/replay.py) has no back-pressure and raises it further (--lcm-queue).
inline constexpr int kControlQueue = 16;

// Subscribes `handler` to `channel` with an explicit queue capacity.
template <class Msg>
lcm::Subscription* Subscribe(lcm::LCM& lcm, const std::string& channel, int queue_capacity,
                             std::function<void(const Msg&)> handler) {
  lcm::Subscription* sub = lcm.subscribe<Msg>(
      channel,
      [handler](const lcm::ReceiveBuffer*, const std::string&, const Msg* msg) { handler(*msg); });
  sub->setQueueCapacity(queue_capacity);
  return sub;
}

// Counters every node reports in its health message.
struct HealthCounters {
  bool ready = false;
  std::string state = "starting";
  int64_t received = 0;
  int64_t rejected = 0;
  int64_t stale = 0;
  int64_t dropped = 0;
  int64_t last_seq = -1;
  double step_time_us = 0.0;
  double max_step_time_us = 0.0;
  void RecordStep(double us) {
    step_time_us = us;
    if (us > max_step_time_us) max_step_time_us = us;
  }
};

occ::health_t ToLcm(const std::string& node, const HealthCounters& c, int64_t utime);

// Monotonic and wall-clock time in microseconds.
int64_t MonotonicUs();
int64_t WallUs();

// Installs SIGINT/SIGTERM handlers that set the returned flag (process-wide).
std::atomic<bool>& InstallStopSignals();

// Runs until SIGINT/SIGTERM or until `keep_going` returns false: handles LCM messages,
// and publishes `counters` on OCC_HEALTH at 10 Hz. Returns the process exit code.
struct RunOptions {
  std::string node_name;
  std::chrono::milliseconds health_period{100};
  std::function<void()> on_idle;  // called at least every health period
  std::function<bool()> keep_going;
  // A node's wall-clock deadline (a bounded wait): called with the monotonic time before
  // every message handled (also between the messages of one drained burst, so that a
  // deadline that passed is acted on before the next input), and polled for no longer than
  // until deadline_us() (< 0: no deadline).
  std::function<void(int64_t now_us)> on_wall;
  std::function<int64_t()> deadline_us;
  // Replaces publishing `counters` (a process hosting several stages sums theirs).
  std::function<void()> publish_health;
};
int RunNode(lcm::LCM& lcm, const HealthCounters& counters, const RunOptions& options);

// Rate-limited log lines for loops and handlers: at most one line per `period`
// per key, with the count of suppressed lines.
class Throttle {
 public:
  explicit Throttle(std::chrono::milliseconds period = std::chrono::seconds(1)) : period_(period) {}
  // Returns true if a line may be written now; `suppressed` gets the count since the last.
  bool Allow(int64_t* suppressed);

 private:
  std::chrono::milliseconds period_;
  int64_t last_us_ = -1;
  int64_t suppressed_ = 0;
};

}  // namespace occ
