#include "launcher/supervisor.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/enum_names.h"
#include "common/node.h"
#include "launcher/exec.h"

namespace occ::launch {
namespace {

constexpr int64_t kPollUs = 20000;  // main loop period: restarts land well within 500 ms

// Forks and execs argv with stdout/stderr to `log_path`, in its own process group.
// `terminal`: the operator's node (graph key `terminal`) keeps the launcher's stdin and
// stderr and stays in its process group, the terminal's foreground group (a background
// group reading the terminal would be stopped by SIGTTIN); stdout goes to the log.
pid_t ForkExec(const std::vector<std::string>& argv, const std::string& log_path,
               const std::string& lcm_url, bool terminal = false) {
  const int log_fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log_fd < 0) return -1;
  const pid_t launcher = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    // Children never outlive the launcher, even one killed with SIGKILL: the kernel kills
    // the child when the launcher dies (and one that died before this line is seen here).
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != launcher) _exit(127);
    dup2(log_fd, STDOUT_FILENO);
    if (!terminal) {
      setpgid(0, 0);
      dup2(log_fd, STDERR_FILENO);
      const int devnull = open("/dev/null", O_RDONLY);
      if (devnull >= 0) dup2(devnull, STDIN_FILENO);
    }
    ExecChild(argv, lcm_url);
  }
  close(log_fd);
  if (pid > 0 && !terminal) setpgid(pid, pid);
  return pid;
}

// A node's process group, or the terminal node alone (it shares the launcher's group).
void SignalNode(const NodeRuntime& n, int sig) {
  if (n.pid > 0) kill(n.spec.terminal ? n.pid : -n.pid, sig);
}

int64_t ProcCpuTicks(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return -1;
  const size_t close_paren = line.rfind(')');
  if (close_paren == std::string::npos) return -1;
  std::istringstream rest(line.substr(close_paren + 2));
  std::string field;
  int64_t utime = 0, stime = 0;
  // Fields after "(comm)": state is field 3; utime, stime are fields 14 and 15.
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stoll(field);
    if (i == 15) stime = std::stoll(field);
  }
  return utime + stime;
}

int DecodeStatus(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 255;
}

}  // namespace

const char* ToString(NodeState s) {
  static constexpr std::array<const char*, 6> kNames = {"waiting",  "starting", "ready",
                                                        "stopping", "exited",   "failed"};
  return EnumName(s, kNames, "?");
}

Supervisor::Supervisor(const Graph& graph, SupervisorOptions options)
    : graph_(graph),
      options_(std::move(options)),
      lcm_(options_.lcm_url),
      start_us_(MonotonicUs()) {
  for (const auto& spec : graph_.nodes) {
    if (!options_.host.empty() && spec.host != options_.host) continue;
    NodeRuntime n;
    n.spec = spec;
    nodes_.push_back(n);
  }
  Subscribe<occ::health_t>(lcm_, channel::kHealth, 100,
                           [this](const occ::health_t& h) { OnHealth(h); });
}

Supervisor::~Supervisor() {
  for (auto& n : nodes_) {
    SignalNode(n, SIGKILL);
  }
  for (pid_t pid : recorder_pids_) {
    if (pid > 0) kill(-pid, SIGKILL);
  }
}

void Supervisor::Event(const std::string& line) {
  std::fprintf(options_.out, "[launch %8.3f s] %s\n", (MonotonicUs() - start_us_) / 1e6,
               line.c_str());
  std::fflush(options_.out);
}

// run.json: what ran, so that reports and replays can find the track, configs and modes
// (graph, graph_file, lcm_url, and nodes: each node's name to its expanded argv, in the
// graph's order). nlohmann::json escapes every string.
void Supervisor::WriteRunInfo() const {
  nlohmann::ordered_json info;
  info["graph"] = graph_.name;
  info["graph_file"] = graph_.file;
  info["lcm_url"] = options_.lcm_url;
  nlohmann::ordered_json& nodes = info["nodes"] = nlohmann::ordered_json::object();
  for (const NodeRuntime& node : nodes_) {
    nodes[node.spec.name] =
        Expand(node.spec.command, options_.run_dir, options_.repo_dir, options_.bin_dir + "/..");
  }
  std::ofstream(options_.run_dir + "/run.json") << info.dump(2) << "\n";
}

namespace {
// The channels ./occ replay plays into the control nodes and compares (tools/replay.py
// INPUTS, OUTPUTS), and the nodes' health.
constexpr const char* kControlChannels =
    "^(OCC_MOTOR_STATE|OCC_TELEOP|OCC_OBSTACLE|OCC_WHEEL_STATE|OCC_WHEEL_PLAN|OCC_WHEEL_FF|"
    "OCC_WHEEL_FB|OCC_MOTOR_CMD|OCC_FF_STATUS|OCC_FB_STATUS|OCC_HEALTH)$";
}  // namespace

void Supervisor::StartRecorder() {
  if (options_.logger.empty() || !graph_.record) return;
  const std::string log = options_.run_dir + "/run.lcmlog";
  // The logger hears every channel: give its socket a large receive buffer so that a
  // busy machine does not make it drop messages (udpm's default is the kernel's).
  std::string url = options_.lcm_url;
  if (url.rfind("udpm://", 0) == 0 && url.find("recv_buf_size") == std::string::npos) {
    url += (url.find('?') == std::string::npos ? "?" : "&") + std::string("recv_buf_size=4194304");
  }
  recorder_pids_[0] = ForkExec({options_.logger, "-q", "-f", "--lcm-url=" + url, log},
                               options_.run_dir + "/lcm-logger.log", options_.lcm_url);
  Event(recorder_pids_[0] > 0 ? "recording every channel to " + log : "cannot start lcm-logger");
  // lcm-logger's one subscription queues 30 messages, a few ticks of a lockstep run: on a
  // busy machine the full recording loses messages. The channels that ./occ replay plays
  // and compares go to a log of their own as well, written by occ_record, whose queue
  // holds seconds of them (src/tools/record_main.cc).
  const std::string control = options_.run_dir + "/control.lcmlog";
  recorder_pids_[1] = ForkExec({options_.bin_dir + "/occ_record", "--lcm-url=" + url,
                                "--channel=" + std::string(kControlChannels), control},
                               options_.run_dir + "/occ_record.log", options_.lcm_url);
  Event(recorder_pids_[1] > 0 ? "recording the replay's channels to " + control
                              : "cannot start occ_record");
}

bool Supervisor::Spawn(NodeRuntime* n) {
  std::vector<std::string> argv =
      Expand(n->spec.command, options_.run_dir, options_.repo_dir, options_.bin_dir + "/..");
  if (argv[0].find('/') == std::string::npos) argv[0] = options_.bin_dir + "/" + argv[0];
  if (access(argv[0].c_str(), X_OK) != 0) {
    Event(n->spec.name + ": cannot execute " + argv[0]);
    return false;
  }
  n->pid = ForkExec(argv, options_.run_dir + "/" + n->spec.name + ".log", options_.lcm_url,
                    n->spec.terminal);
  if (n->pid < 0) return false;
  n->state = n->spec.wait_ready ? NodeState::kStarting : NodeState::kReady;
  n->started_us = MonotonicUs();
  n->last_health_us = -1;
  n->cpu_ticks = 0;
  n->cpu_sample_us = n->started_us;
  Event(n->spec.name + ": started pid " + std::to_string(n->pid) + " (" + argv[0] + ")");
  return true;
}

void Supervisor::OnHealth(const occ::health_t& h) {
  for (auto& n : nodes_) {
    if (n.spec.name != h.node || n.pid < 0) continue;
    n.last_health_us = MonotonicUs();
    // An e-stop is an event of the graph, shown whatever the status table's period.
    const bool estop = h.state.rfind("E-STOP", 0) == 0, was = n.says.rfind("E-STOP", 0) == 0;
    if (estop != was || (estop && h.state != n.says)) {
      Event(n.spec.name + ": " + (estop ? h.state : "e-stop released (" + h.state + ")"));
    }
    n.says = h.state;
    if (h.ready && n.state == NodeState::kStarting) {
      n.state = NodeState::kReady;
      const double s = (n.last_health_us - n.started_us) / 1e6;
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%.2f", s);
      Event(n.spec.name + ": ready after " + buf + " s");
    }
  }
}

void Supervisor::StartNextIfReady() {
  if (stopping_ || next_to_start_ >= nodes_.size()) return;
  if (next_to_start_ > 0) {
    NodeRuntime& prev = nodes_[next_to_start_ - 1];
    if (prev.state == NodeState::kStarting) {
      if (MonotonicUs() - prev.started_us > prev.spec.ready_timeout_s * 1e6) {
        BeginStop(prev.spec.name + " did not report ready within " +
                      std::to_string(prev.spec.ready_timeout_s) + " s",
                  1);
      }
      return;
    }
  }
  NodeRuntime& next = nodes_[next_to_start_++];
  if (!Spawn(&next)) {
    next.state = NodeState::kFailed;
    BeginStop("could not start " + next.spec.name, 1);
  }
}

void Supervisor::OnExit(NodeRuntime* n, int status) {
  n->last_exit = DecodeStatus(status);
  n->pid = -1;
  const std::string what = n->spec.name + ": exited with status " + std::to_string(n->last_exit);
  if (stopping_) {
    n->state = n->last_exit == 0 || n->state == NodeState::kStopping ? NodeState::kExited
                                                                     : NodeState::kFailed;
    Event(what);
    return;
  }
  const bool clean = n->last_exit == 0;
  const bool restart =
      n->spec.restart == Restart::kAlways || (n->spec.restart == Restart::kOnFailure && !clean);
  if (restart) {
    ScheduleRestart(n, what);
    return;
  }
  n->state = clean ? NodeState::kExited : NodeState::kFailed;
  Event(what);
  if (n->spec.ends_graph && clean) {
    BeginStop(n->spec.name + " finished", 0);
  } else {
    BeginStop(n->spec.name + (clean ? " ended" : " failed") + " and has restart: never", 1);
  }
}

// Backoff and limit (graph.h): the restart is due after the node's current delay, or the
// node is marked failed; a required node's failure stops the graph.
void Supervisor::ScheduleRestart(NodeRuntime* n, const std::string& what) {
  const int64_t now = MonotonicUs();
  const NodeSpec& spec = n->spec;
  while (!n->restart_us.empty() && now - n->restart_us.front() > spec.restart_window_s * 1e6) {
    n->restart_us.pop_front();
  }
  if (static_cast<int>(n->restart_us.size()) >= spec.max_restarts) {
    n->state = NodeState::kFailed;
    exit_code_ = 1;
    char why[128];
    std::snprintf(why, sizeof(why), "%zu restarts within %.0f s: marked failed",
                  n->restart_us.size(), spec.restart_window_s);
    Event(what + ", " + why);
    if (spec.required) BeginStop("required node " + spec.name + " failed", 1);
    return;
  }
  const bool ran_long = now - n->started_us > spec.max_restart_delay_s * 1e6;
  if (n->next_delay_s < 0.0 || ran_long) n->next_delay_s = spec.restart_delay_s;
  n->restart_us.push_back(now);
  n->restart_at_us = now + static_cast<int64_t>(n->next_delay_s * 1e6);
  n->state = NodeState::kWaiting;
  char delay[64];
  std::snprintf(delay, sizeof(delay), " in %.2f s", n->next_delay_s);
  Event(what + ", restarting (restart " + std::to_string(n->restarts + 1) + delay + ")");
  n->next_delay_s = std::min(2.0 * n->next_delay_s, spec.max_restart_delay_s);
}

void Supervisor::RestartDue() {
  if (stopping_) return;
  const int64_t now = MonotonicUs();
  for (auto& n : nodes_) {
    if (n.restart_at_us < 0 || now < n.restart_at_us) continue;
    n.restart_at_us = -1;
    ++n.restarts;
    if (!Spawn(&n)) {
      n.state = NodeState::kFailed;
      BeginStop("could not restart " + n.spec.name, 1);
      return;
    }
  }
}

// A node whose health has gone silent is alive to the kernel but dead to the graph: it is
// killed, and its exit takes the restart policy.
void Supervisor::CheckLiveness() {
  if (stopping_) return;
  const int64_t now = MonotonicUs();
  for (auto& n : nodes_) {
    if (n.pid < 0 || !n.spec.wait_ready || n.last_health_us < 0) continue;
    const double silent_s = (now - n.last_health_us) / 1e6;
    if (silent_s <= n.spec.liveness_timeout_s) continue;
    char why[96];
    std::snprintf(why, sizeof(why), ": health silent for %.2f s (liveness %.2f s): SIGKILL",
                  silent_s, n.spec.liveness_timeout_s);
    Event(n.spec.name + why);
    SignalNode(n, SIGKILL);
    n.last_health_us = -1;  // once per life
  }
}

void Supervisor::Reap() {
  int status = 0;
  pid_t pid;
  while ((pid = waitpid(-1, &status, WNOHANG)) > 0) {
    bool recorder = false;
    for (size_t i = 0; i < recorder_pids_.size(); ++i) {
      if (pid != recorder_pids_[i]) continue;
      recorder_pids_[i] = -1;
      recorder = true;
      if (!stopping_) {
        Event(std::string(i == 0 ? "lcm-logger" : "occ_record") + " exited with status " +
              std::to_string(DecodeStatus(status)));
      }
    }
    if (recorder) continue;
    for (auto& n : nodes_) {
      if (n.pid == pid) OnExit(&n, status);
    }
  }
}

void Supervisor::BeginStop(const std::string& why, int exit_code) {
  if (stopping_) return;
  stopping_ = true;
  exit_code_ = exit_code;
  Event("stopping graph: " + why);
}

bool Supervisor::StopStep() {
  // Stop in reverse start order: each node gets SIGTERM once the nodes started
  // after it have exited, and SIGKILL after its stop timeout.
  const int64_t now = MonotonicUs();
  for (auto it = nodes_.rbegin(); it != nodes_.rend(); ++it) {
    NodeRuntime& n = *it;
    if (n.pid < 0) continue;
    if (n.stop_sent_us < 0) {
      SignalNode(n, SIGTERM);
      n.stop_sent_us = now;
      n.state = NodeState::kStopping;
    } else if (now - n.stop_sent_us > n.spec.stop_timeout_s * 1e6) {
      Event(n.spec.name + ": no exit " + std::to_string(n.spec.stop_timeout_s) +
            " s after SIGTERM, sending SIGKILL");
      SignalNode(n, SIGKILL);
      n.stop_sent_us = now + 3600 * 1000000LL;  // once
      n.last_exit = 128 + SIGKILL;
    }
    return false;
  }
  bool recording = false;
  for (pid_t pid : recorder_pids_) {
    if (pid <= 0) continue;
    kill(-pid, SIGINT);  // lcm-logger and occ_record flush and close their logs on SIGINT
    recording = true;
  }
  return !recording;
}

void Supervisor::SampleCpu() {
  const int64_t now = MonotonicUs();
  const double hz = static_cast<double>(sysconf(_SC_CLK_TCK));
  for (auto& n : nodes_) {
    if (n.pid < 0) continue;
    const int64_t ticks = ProcCpuTicks(n.pid);
    if (ticks < 0) continue;
    const double dt = (now - n.cpu_sample_us) / 1e6;
    if (dt > 0) n.cpu_percent = 100.0 * (ticks - n.cpu_ticks) / hz / dt;
    n.cpu_ticks = ticks;
    n.cpu_sample_us = now;
  }
}

void Supervisor::PrintStatus() {
  SampleCpu();
  const int64_t now = MonotonicUs();
  std::fprintf(options_.out, "%-16s %-10s %-9s %7s %8s %6s %9s  %s\n", "node", "host", "state",
               "pid", "restarts", "cpu%", "health", "says");
  for (const auto& n : nodes_) {
    char age[32] = "-";
    if (n.last_health_us >= 0)
      std::snprintf(age, sizeof(age), "%.1fs", (now - n.last_health_us) / 1e6);
    std::fprintf(options_.out, "%-16s %-10s %-9s %7d %8d %6.1f %9s  %.40s\n", n.spec.name.c_str(),
                 n.spec.host.c_str(), ToString(n.state), static_cast<int>(n.pid), n.restarts,
                 n.cpu_percent, age, n.says.c_str());
  }
  std::fflush(options_.out);
}

void Supervisor::Poll() {
  pollfd pfd{lcm_.getFileno(), POLLIN, 0};
  if (poll(&pfd, 1, static_cast<int>(kPollUs / 1000)) > 0) {
    while (lcm_.handleTimeout(0) > 0) {
    }
  }
  CheckLiveness();
  Reap();
  RestartDue();
  StartNextIfReady();
  const int64_t now = MonotonicUs();
  if (options_.status_period_s > 0 && now - last_status_us_ > options_.status_period_s * 1e6) {
    PrintStatus();
    last_status_us_ = now;
  }
}

int Supervisor::Run(const std::atomic<bool>& stop) {
  if (nodes_.empty()) {
    Event("no nodes for host '" + options_.host + "' in " + graph_.file);
    return 1;
  }
  WriteRunInfo();
  StartRecorder();
  while (true) {
    if (stop.load()) BeginStop("signal", exit_code_);
    Poll();
    if (stopping_ && StopStep()) break;
  }
  for (const auto& n : nodes_) {
    if (n.state == NodeState::kFailed && exit_code_ == 0) exit_code_ = 1;
    if (n.last_exit != 0 && n.last_exit != 128 + SIGTERM && exit_code_ == 0) exit_code_ = 1;
  }
  if (options_.status_period_s > 0) PrintStatus();
  Event(exit_code_ == 0 ? "graph ended cleanly" : "graph ended with failures");
  return exit_code_;
}

}  // namespace occ::launch
