// Process graph files (config/graphs/*.yaml): which nodes to start, on which host,
// in which order, and how to supervise them. Loaded once, validated by ConfigReader.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace occ::launch {

enum class Restart { kNever, kAlways, kOnFailure };

struct NodeSpec {
  std::string name;  // unique in the graph; also its health_t.node name
  std::vector<std::string>
      command;                 // argv; argv[0] relative to the build's bin/ unless it has a '/'
  std::string host = "local";  // which machine runs it (--host selects)
  Restart restart = Restart::kNever;
  double ready_timeout_s = 10.0;  // next node starts when this one reports ready
  bool wait_ready = true;         // false: do not wait for a health message (e.g. tools)
  double stop_timeout_s = 7.0;    // SIGTERM, then SIGKILL after this long (as procman)
  bool simulator = false;         // a simulator: the graph must run isolated
  bool ends_graph = false;        // the graph stops when this node exits cleanly
  bool enabled = true;            // false: listed but not started (e.g. through a variable)
  bool check = true;              // false: a binary without --check (occ_launch --check)
  bool terminal = false;          // the operator's node: the launcher's terminal (stdin, stderr)
  int realtime_priority = 0;      // > 0: SCHED_FIFO at this priority (the motor bridge's unit)
  // Restarts back off: the first after restart_delay_s, each next one twice as late, up to
  // max_restart_delay_s (back to the first delay after a run longer than that). More than
  // max_restarts within restart_window_s: the node is marked failed and not restarted.
  double restart_delay_s = 0.1;
  double max_restart_delay_s = 5.0;
  int max_restarts = 5;
  double restart_window_s = 60.0;
  bool required = false;  // its failure stops the graph (the motor bridge, the drivetrain)
  // Liveness: a node that has reported health and then stays silent this long is killed
  // (SIGKILL) and restarted by its policy. Only for nodes with wait_ready (health).
  double liveness_timeout_s = 1.0;
};

struct Graph {
  std::string file;
  std::string name;
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  bool record = true;  // lcm-logger records every channel into the run folder
  std::vector<NodeSpec> nodes;
  bool HasSimulator() const;
};

// Variables: a graph may declare `vars:` (name: default value); after the file is parsed,
// every ${NAME} in a string value is replaced by `overrides[NAME]` or that default, so one
// graph serves several control modes (e.g. --set FF_MODE=exact). A value is substituted
// into parsed strings, never into the YAML text, and into a command word by word: whatever
// it holds, it stays one value, one argument. Write values that hold ${...} in YAML block
// style (a flow map's braces would clash). Nodes with `enabled: false` are dropped. Throws
// ConfigError naming the file, key and value (an unknown ${NAME} included).
using Vars = std::map<std::string, std::string>;
Graph LoadGraph(const std::string& path, const Vars& overrides = {});
Graph ParseGraph(const std::string& yaml, const std::string& origin, const Vars& overrides = {});

// Replaces ${RUN_DIR}, ${REPO} and ${BUILD} in every argument. ${OCC_SHARE} is another name
// for ${REPO}: the checkout's root, or <prefix>/share/occ where occ_launch is installed.
std::vector<std::string> Expand(const std::vector<std::string>& argv, const std::string& run_dir,
                                const std::string& repo, const std::string& build);

}  // namespace occ::launch
