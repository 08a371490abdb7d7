// occ_launch: spawns a process graph (config/graphs/*.yaml) and supervises it.
//   in:  graph file; OCC_HEALTH from every node (readiness, liveness)
//   out: child processes with LCM_DEFAULT_URL set, per-node logs and run.lcmlog in
//        the run folder, a live status table, exit 0 iff every node ended cleanly
//   A graph with a simulator runs in a private network namespace (docs/DESIGN.md §4).
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "common/config.h"
#include "common/node.h"
#include "launcher/graph.h"
#include "launcher/isolation.h"
#include "launcher/supervisor.h"
#include "launcher/systemd.h"

namespace fs = std::filesystem;

namespace {

std::string Timestamp() {
  char buf[32];
  const std::time_t t = std::time(nullptr);
  std::strftime(buf, sizeof(buf), "%Y%m%d-%H%M%S", std::localtime(&t));
  return buf;
}

std::string SelfDir() { return fs::canonical("/proc/self/exe").parent_path().string(); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Spawns and supervises an OCC process graph"};
  std::string graph_file, host, run_dir, lcm_url, emit_dir;
  bool allow_shared = false, no_isolation = false, no_record = false;
  double status_s = isatty(STDOUT_FILENO) ? 1.0 : 0.0;
  app.add_option("graph", graph_file, "graph file, e.g. config/graphs/sim.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--host", host, "start only the nodes of this host");
  app.add_option("--run-dir", run_dir, "folder for logs and the recording (default out/runs/...)");
  app.add_option("--lcm-url", lcm_url, "override the graph's LCM URL");
  app.add_option("--status-interval-s", status_s, "status table period (0 = events only)");
  app.add_flag("--no-record", no_record,
               "do not record (lcm-logger: run.lcmlog; occ_record: control.lcmlog)");
  app.add_flag("--no-isolation", no_isolation,
               "do not create a private network namespace for a simulator graph");
  app.add_flag("--allow-shared-network", allow_shared,
               "let a simulator graph run on a shared network (can reach real robots!)");
  std::vector<std::string> sets;
  app.add_option("--set", sets, "override a graph variable: NAME=VALUE (repeatable)");
  app.add_option("--emit-systemd", emit_dir,
                 "write systemd units for --host's nodes to DIR and exit");
  CLI11_PARSE(app, argc, argv);

  occ::launch::Graph graph;
  occ::launch::Vars vars;
  for (const auto& kv : sets) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::fprintf(stderr, "occ_launch: --set %s: expected NAME=VALUE\n", kv.c_str());
      return 2;
    }
    vars[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  try {
    graph = occ::launch::LoadGraph(graph_file, vars);
  } catch (const occ::ConfigError& e) {
    std::fprintf(stderr, "occ_launch: %s\n", e.what());
    return 2;
  }
  const std::string bin_dir = SelfDir();
  const std::string repo_dir = fs::current_path().string();
  if (!lcm_url.empty()) graph.lcm_url = lcm_url;

  if (!emit_dir.empty()) {
    fs::create_directories(emit_dir);
    for (const auto& p : occ::launch::EmitSystemdUnits(graph, host, emit_dir, repo_dir, bin_dir)) {
      std::printf("wrote %s\n", p.c_str());
    }
    return 0;
  }

  if (graph.HasSimulator() && !occ::launch::InPrivateNetwork()) {
    if (getenv("OCC_ISOLATED") != nullptr) {
      std::fprintf(stderr, "occ_launch: could not create a private network namespace\n");
      return 2;
    }
    if (!no_isolation) {
      std::vector<std::string> self(argv, argv + argc);
      self[0] = bin_dir + "/occ_launch";
      const std::string why = occ::launch::ReexecIsolated(self);
      std::fprintf(stderr, "occ_launch: %s\n", why.c_str());
      return 2;
    }
    if (!allow_shared) {
      std::fprintf(stderr,
                   "occ_launch: refusing to run simulator graph %s on the shared network "
                   "(LCM URL %s): a simulation must never be able to command a real robot. "
                   "Drop --no-isolation, or pass --allow-shared-network if you mean it.\n",
                   graph.file.c_str(), graph.lcm_url.c_str());
      return 2;
    }
  }

  if (run_dir.empty()) run_dir = "out/runs/" + Timestamp() + "-" + graph.name;
  fs::create_directories(run_dir);
  occ::launch::SupervisorOptions opt;
  opt.repo_dir = repo_dir;
  opt.bin_dir = bin_dir;
  opt.run_dir = fs::absolute(run_dir).string();
  opt.host = host;
  opt.lcm_url = graph.lcm_url;
  opt.status_period_s = status_s;
  if (!no_record) {
    opt.logger = fs::path(OCC_LCM_BIN_DIR) / "lcm-logger";
  }
  std::printf("[launch] graph %s, run folder %s, LCM %s%s\n", graph.name.c_str(),
              opt.run_dir.c_str(), graph.lcm_url.c_str(),
              occ::launch::InPrivateNetwork() ? " (private network namespace)" : "");
  occ::launch::Supervisor supervisor(graph, opt);
  return supervisor.Run(occ::InstallStopSignals());
}
