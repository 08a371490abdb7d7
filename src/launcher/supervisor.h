// Supervises the processes of one graph: ordered, health-gated start; restart
// policies; SIGTERM then SIGKILL on stop; per-node log files; a status table.
//
// Single-threaded: Poll() reaps children, handles LCM health messages, starts the
// next node and restarts crashed ones. It never throws once running.
#pragma once

#include <sys/types.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <deque>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <string>
#include <vector>

#include "launcher/graph.h"
#include "occ/health_t.hpp"

namespace occ::launch {

struct SupervisorOptions {
  std::string repo_dir;
  std::string bin_dir;  // where relative commands are found
  std::string run_dir;  // log files and the recording go here
  std::string host;     // only this host's nodes ("" = all)
  std::string lcm_url;
  std::string logger;            // lcm-logger binary; "" = do not record
  double status_period_s = 1.0;  // status table period; 0 = events only
  std::FILE* out = stdout;
};

enum class NodeState { kWaiting, kStarting, kReady, kStopping, kExited, kFailed };
const char* ToString(NodeState s);

struct NodeRuntime {
  NodeSpec spec;
  NodeState state = NodeState::kWaiting;
  pid_t pid = -1;
  int restarts = 0;
  int last_exit = 0;            // exit status, or 128 + signal
  int64_t started_us = 0;       // monotonic
  int64_t last_health_us = -1;  // monotonic time of the last health message
  std::string says;             // its health's state text ("running", "E-STOP by cli", ...)
  int64_t stop_sent_us = -1;
  double cpu_percent = 0.0;
  int64_t cpu_ticks = 0;
  int64_t cpu_sample_us = 0;
  std::deque<int64_t> restart_us;  // monotonic times of the restarts within the window
  int64_t restart_at_us = -1;      // a restart is due then (backoff), or -1
  double next_delay_s = -1.0;      // the backoff's next delay (< 0: the spec's first)
};

class Supervisor {
 public:
  Supervisor(const Graph& graph, SupervisorOptions options);
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // Runs until the graph ends or `stop` is set; returns 0 iff every node ended cleanly.
  int Run(const std::atomic<bool>& stop);
  const std::vector<NodeRuntime>& nodes() const { return nodes_; }

 private:
  void Poll();
  void StartNextIfReady();
  bool Spawn(NodeRuntime* n);
  void Reap();
  void OnExit(NodeRuntime* n, int status);
  void ScheduleRestart(NodeRuntime* n, const std::string& what);
  void RestartDue();
  void CheckLiveness();
  void OnHealth(const occ::health_t& h);
  void BeginStop(const std::string& why, int exit_code);
  bool StopStep();  // true once everything has exited
  void SampleCpu();
  void PrintStatus();
  void Event(const std::string& line);
  void StartRecorder();
  void WriteRunInfo() const;

  Graph graph_;
  SupervisorOptions options_;
  lcm::LCM lcm_;
  int64_t start_us_ = 0;
  std::vector<NodeRuntime> nodes_;
  size_t next_to_start_ = 0;
  bool stopping_ = false;
  int exit_code_ = 0;
  // lcm-logger processes: every channel to run.lcmlog; the replay's inputs alone to
  // inputs.lcmlog (a few messages a tick: its queue keeps up where the full one drops).
  std::array<pid_t, 2> recorder_pids_{-1, -1};
  int64_t last_status_us_ = 0;
};

}  // namespace occ::launch
