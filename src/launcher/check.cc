#include "launcher/check.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "launcher/exec.h"

namespace fs = std::filesystem;

namespace occ::launch {
namespace {

// The last line of a captured output that says something (not CLI11's "Run with --help"
// hint), without spdlog's time stamp.
std::string LastWords(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (line.rfind("Run with --help", 0) == 0) continue;  // CLI11's hint after its error
    last = line;
  }
  if (last.size() > 2 && last[0] == '[') {  // "[2026-...] [error] feedback: ..."
    const size_t level_end = last.find("] ", last.find("] ") + 2);
    if (level_end != std::string::npos) last = last.substr(level_end + 2);
  }
  return last;
}

// Runs argv with stdout and stderr into `log`; the exit status, or -1 on timeout.
int RunCaptured(const std::vector<std::string>& argv, const std::string& log, double timeout_s) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
    }
    ExecChild(argv, "memq://");  // argv[0] is a path: no PATH search
  }
  if (pid < 0) return -2;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

NodeCheck CheckNode(const NodeSpec& spec, const CheckOptions& o, const std::string& scratch) {
  NodeCheck c;
  c.node = spec.name;
  std::vector<std::string> argv = Expand(spec.command, scratch, o.repo_dir, o.bin_dir + "/..");
  if (argv[0].find('/') == std::string::npos) argv[0] = o.bin_dir + "/" + argv[0];
  c.binary = argv[0];
  if (access(argv[0].c_str(), X_OK) != 0) {
    c.why = "no executable " + argv[0] + " (is the build up to date?)";
    return c;
  }
  argv.push_back("--check");
  const std::string log = scratch + "/" + spec.name + ".check.log";
  const int rc = RunCaptured(argv, log, o.timeout_s);
  c.passed = rc == 0;
  if (rc == -1) {
    std::ostringstream why;
    why << "did not finish its check within " << o.timeout_s << " s";
    c.why = why.str();
  } else if (rc != 0) {
    c.why = "exit " + std::to_string(rc) + ": " + LastWords(log);
  }
  return c;
}

}  // namespace

std::vector<NodeCheck> CheckGraph(const Graph& graph, const CheckOptions& options) {
  char tmpl[] = "/tmp/occ-check-XXXXXX";
  const char* scratch = mkdtemp(tmpl);
  std::vector<NodeCheck> out;
  for (const NodeSpec& spec : graph.nodes) {
    if (!options.host.empty() && spec.host != options.host) continue;
    if (!spec.check) continue;
    out.push_back(CheckNode(spec, options, scratch ? scratch : "/tmp"));
  }
  if (scratch) fs::remove_all(scratch);
  return out;
}

bool ReportChecks(const std::vector<NodeCheck>& checks, const std::string& graph_name) {
  bool all = true;
  for (const NodeCheck& c : checks) {
    if (c.passed) {
      std::printf("[check] %s: node %s: ok\n", graph_name.c_str(), c.node.c_str());
    } else {
      std::printf("[check] %s: node %s (%s): FAILED, %s\n", graph_name.c_str(), c.node.c_str(),
                  c.binary.c_str(), c.why.c_str());
      all = false;
    }
  }
  std::fflush(stdout);
  return all;
}

}  // namespace occ::launch
