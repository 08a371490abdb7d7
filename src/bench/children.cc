#include "bench/children.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>
#include <thread>

namespace occ::bench {

namespace {

pid_t ForkExec(const std::vector<std::string>& argv, const std::string& log_file) {
  if (argv.empty() || access(argv[0].c_str(), X_OK) != 0) return -1;
  const pid_t pid = fork();
  if (pid != 0) return pid;
  const int fd = open(log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd >= 0) {
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    close(fd);
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  execv(args[0], args.data());
  _exit(127);
}

int ExitCode(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

ChildGroup::~ChildGroup() { StopAll(); }

const Child& ChildGroup::Spawn(const std::string& name, const std::vector<std::string>& argv,
                               const std::string& log_file) {
  const pid_t pid = ForkExec(argv, log_file);
  if (pid < 0) {
    throw std::runtime_error("cannot start " + name + ": " +
                             (argv.empty() ? std::string("no command") : argv[0]) +
                             " is not an executable (build it: ./occ build)");
  }
  children_.push_back({name, pid});
  return children_.back();
}

std::vector<std::string> ChildGroup::Exited() {
  std::vector<std::string> out;
  for (Child& c : children_) {
    if (c.pid < 0) continue;
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
      out.push_back(c.name + " (exit " + std::to_string(ExitCode(status)) + ")");
      c.pid = -1;
    }
  }
  return out;
}

void ChildGroup::StopAll() {
  for (const Child& c : children_) {
    if (c.pid > 0) kill(c.pid, SIGTERM);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  for (Child& c : children_) {
    while (c.pid > 0) {
      int status = 0;
      if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
        c.pid = -1;
      } else if (std::chrono::steady_clock::now() > deadline) {
        kill(c.pid, SIGKILL);
        waitpid(c.pid, &status, 0);
        c.pid = -1;
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
  }
  children_.clear();
}

int RunToCompletion(const std::vector<std::string>& argv, const std::string& log_file) {
  const pid_t pid = ForkExec(argv, log_file);
  if (pid < 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return ExitCode(status);
}

}  // namespace occ::bench
