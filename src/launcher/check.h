// occ_launch --check: every node of a graph parses its flags and loads its files
// (`<node binary> ... --check`) without starting, so that a graph with a wrong flag, a
// missing file or a bad value is refused before any of it runs.
#pragma once

#include <string>
#include <vector>

#include "launcher/graph.h"

namespace occ::launch {

struct NodeCheck {
  std::string node;
  std::string binary;  // the resolved argv[0]
  bool passed = false;
  std::string why;  // why it failed: the binary missing, its exit status and its last words
};

struct CheckOptions {
  std::string host;      // only this host's nodes ("": all)
  std::string repo_dir;  // ${REPO} and ${OCC_SHARE}
  std::string bin_dir;   // the build's bin/ (node binaries without a '/')
  double timeout_s = 10.0;
};

// Runs every started node of `graph` with --check appended, one after the other, with
// LCM_DEFAULT_URL=memq:// (a check never reaches the network) and ${RUN_DIR} a scratch
// folder; a node passes when it exits 0 within the timeout.
std::vector<NodeCheck> CheckGraph(const Graph& graph, const CheckOptions& options);

// Prints one line per node and returns true when all passed.
bool ReportChecks(const std::vector<NodeCheck>& checks, const std::string& graph_name);

}  // namespace occ::launch
