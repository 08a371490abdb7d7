// Command-line flags that several control nodes share, declared once so that their names,
// ranges and help texts agree (CLI11).
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace occ {

// --lcm-queue N: the capacity of each input subscription's queue (kControlQueue by default,
// docs/DESIGN.md §3; a replay, which has no back-pressure, raises it: tools/replay.py).
void AddLcmQueueFlag(CLI::App& app, int* capacity);

// --<flag> S overriding the config key `config_key` (a wait for the tick's input, in
// seconds, 0-10); `value` keeps a negative default, meaning "the config's".
void AddSyncWaitFlag(CLI::App& app, const std::string& flag, const std::string& config_key,
                     double* value);

// --check: parse the flags, load and check every file they name, then exit 0 without
// opening LCM or any device (occ_launch --check runs every node of a graph so).
void AddCheckFlag(CLI::App& app, bool* check);
// What a node prints when --check passed.
void ReportCheckPassed(const std::string& node);

// --<prefix>config FILE: a stage's config file; `what` names it in --help.
void AddConfigFlag(CLI::App& app, const std::string& prefix, std::string* file,
                   const std::string& what);

}  // namespace occ
