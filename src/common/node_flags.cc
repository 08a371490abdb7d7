#include "common/node_flags.h"

#include <CLI/CLI.hpp>
#include <cstdio>

namespace occ {

void AddLcmQueueFlag(CLI::App& app, int* capacity) {
  app.add_option(
         "--lcm-queue", *capacity,
         "capacity of each input subscription's queue (1: docs/DESIGN.md §3; a replay, which "
         "has no back-pressure, raises it: tools/replay.py)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
}

void AddSyncWaitFlag(CLI::App& app, const std::string& flag, const std::string& config_key,
                     double* value) {
  app.add_option(flag, *value,
                 "override the config's " + config_key +
                     " (lockstep graphs: the simulator's lockstep timeout)")
      ->check(CLI::Range(0.0, 10.0));
}

void AddConfigFlag(CLI::App& app, const std::string& prefix, std::string* file,
                   const std::string& what) {
  app.add_option("--" + prefix + "config", *file, what)->capture_default_str();
}

void AddCheckFlag(CLI::App& app, bool* check) {
  app.add_flag("--check", *check,
               "parse the flags, load and check the files they name, exit 0 without starting");
}

void ReportCheckPassed(const std::string& node) {
  std::printf("%s: check passed (flags parsed, files loaded)\n", node.c_str());
}

}  // namespace occ
