// The benchmark's child processes: spawned with their output in a log file, stopped
// (SIGTERM, then SIGKILL after a grace period) when the group goes out of scope.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace occ::bench {

struct Child {
  std::string name;
  pid_t pid = -1;
};

class ChildGroup {
 public:
  ChildGroup() = default;
  ~ChildGroup();
  ChildGroup(const ChildGroup&) = delete;
  ChildGroup& operator=(const ChildGroup&) = delete;

  // Starts argv[0] (a path) with stdout and stderr appended to `log_file`. Throws
  // std::runtime_error naming the binary if it cannot be started.
  const Child& Spawn(const std::string& name, const std::vector<std::string>& argv,
                     const std::string& log_file);
  // Names of children that have exited since they were spawned (a crash).
  std::vector<std::string> Exited();
  void StopAll();
  const std::vector<Child>& children() const { return children_; }

 private:
  std::vector<Child> children_;
};

// Runs argv to completion with its output in `log_file`; returns its exit status
// (128 + signal if killed), or -1 if it could not be started.
int RunToCompletion(const std::vector<std::string>& argv, const std::string& log_file);

}  // namespace occ::bench
