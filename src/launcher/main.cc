// occ_launch: spawns a process graph (config/graphs/*.yaml) and supervises it.
//   in:  graph file; OCC_HEALTH from every node (readiness, liveness)
//   out: child processes with LCM_DEFAULT_URL set, per-node logs and run.lcmlog in
//        the run folder, a live status table, exit 0 iff every node ended cleanly
//   A graph with a simulator runs in a private network namespace (docs/DESIGN.md §4).
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/config.h"
#include "common/node.h"
#include "common/share.h"
#include "launcher/check.h"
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

// ${REPO} / ${OCC_SHARE}: <prefix>/share/occ (or $OCC_SHARE) where occ_launch is installed,
// else the working directory (the checkout's root, as in the build tree).
std::string RepoDir() {
  const std::string share = occ::InstalledShareDir();
  return share.empty() ? fs::current_path().string() : share;
}

// The lcm-logger installed next to occ_launch, else the venv's one found at configure time.
fs::path LcmLogger(const std::string& bin_dir) {
  const fs::path installed = fs::path(bin_dir) / "lcm-logger";
  return fs::exists(installed) ? installed : fs::path(OCC_LCM_BIN_DIR) / "lcm-logger";
}

struct Flags {
  std::string graph_file, host, run_dir, lcm_url, emit_dir, systemd_user;
  bool allow_shared = false, no_isolation = false, no_record = false, check = false;
  double status_s = isatty(STDOUT_FILENO) ? 1.0 : 0.0;
  std::vector<std::string> sets;
};

void AddFlags(CLI::App& app, Flags* f) {
  app.add_option("graph", f->graph_file, "graph file, e.g. config/graphs/sim.yaml")
      ->required()
      ->transform([](std::string path) { return occ::ResolveShared(path); })
      ->check(CLI::ExistingFile);
  app.add_option("--host", f->host, "start only the nodes of this host");
  app.add_option("--run-dir", f->run_dir,
                 "folder for logs and the recording (default out/runs/...)");
  app.add_option("--lcm-url", f->lcm_url, "override the graph's LCM URL");
  app.add_option("--status-interval-s", f->status_s, "status table period (0 = events only)");
  app.add_flag("--no-record", f->no_record,
               "do not record (lcm-logger: run.lcmlog; occ_record: control.lcmlog)");
  app.add_flag("--no-isolation", f->no_isolation,
               "do not create a private network namespace for a simulator graph");
  app.add_flag("--allow-shared-network", f->allow_shared,
               "let a simulator graph run on a shared network (can reach real robots!)");
  app.add_option("--set", f->sets, "override a graph variable: NAME=VALUE (repeatable)");
  app.add_flag("--check", f->check,
               "check the graph without starting it: every node parses its flags and loads "
               "its files (<node> --check); exit 2 naming each node that fails");
  app.add_option("--emit-systemd", f->emit_dir,
                 "write systemd units for --host's nodes (and the recorder) to DIR and exit");
  app.add_option("--systemd-user", f->systemd_user,
                 "User= of the units (default: the user running occ_launch)");
}

// The graph with the --set variables and --lcm-url applied; nothing (after an error message)
// where a --set is malformed or the graph does not load.
std::optional<occ::launch::Graph> LoadGraphWithFlags(const Flags& flags) {
  occ::launch::Vars vars;
  for (const auto& kv : flags.sets) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::fprintf(stderr, "occ_launch: --set %s: expected NAME=VALUE\n", kv.c_str());
      return std::nullopt;
    }
    vars[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  occ::launch::Graph graph;
  try {
    graph = occ::launch::LoadGraph(flags.graph_file, vars);
  } catch (const occ::ConfigError& e) {
    std::fprintf(stderr, "occ_launch: %s\n", e.what());
    return std::nullopt;
  }
  if (!flags.lcm_url.empty()) graph.lcm_url = flags.lcm_url;
  return graph;
}

int EmitSystemd(const occ::launch::Graph& graph, const Flags& flags, const std::string& repo_dir,
                const std::string& bin_dir) {
  fs::create_directories(flags.emit_dir);
  occ::launch::SystemdOptions o;
  o.host = flags.host;
  o.dir = flags.emit_dir;
  o.repo_dir = repo_dir;
  o.bin_dir = bin_dir;
  o.logger = (fs::path(OCC_LCM_BIN_DIR) / "lcm-logger").string();
  o.user = flags.systemd_user;
  if (o.user.empty()) {
    const passwd* pw = getpwuid(geteuid());
    o.user = pw != nullptr ? pw->pw_name : "root";
  }
  for (const auto& p : occ::launch::EmitSystemdUnits(graph, o)) {
    std::printf("wrote %s\n", p.c_str());
  }
  return 0;
}

// A simulator graph outside a private network namespace re-executes itself inside one, or
// runs on the shared network only with --no-isolation and --allow-shared-network. Returns
// true where this process may go on; otherwise it has printed why.
bool IsolatedEnough(const occ::launch::Graph& graph, const Flags& flags, int argc, char** argv,
                    const std::string& bin_dir) {
  if (!graph.HasSimulator() || occ::InPrivateNetwork()) return true;
  if (getenv("OCC_ISOLATED") != nullptr) {
    std::fprintf(stderr, "occ_launch: could not create a private network namespace\n");
    return false;
  }
  if (!flags.no_isolation) {
    std::vector<std::string> self(argv, argv + argc);
    self[0] = bin_dir + "/occ_launch";
    const std::string why = occ::launch::ReexecIsolated(self);
    std::fprintf(stderr, "occ_launch: %s\n", why.c_str());
    return false;
  }
  if (!flags.allow_shared) {
    std::fprintf(stderr,
                 "occ_launch: refusing to run simulator graph %s on the shared network "
                 "(LCM URL %s): a simulation must never be able to command a real robot. "
                 "Drop --no-isolation, or pass --allow-shared-network if you mean it.\n",
                 graph.file.c_str(), graph.lcm_url.c_str());
    return false;
  }
  return true;
}

// Every node's --check (check.h); prints a line per node.
bool Check(const occ::launch::Graph& graph, const Flags& flags, const std::string& repo_dir,
           const std::string& bin_dir) {
  occ::launch::CheckOptions o;
  o.host = flags.host;
  o.repo_dir = repo_dir;
  o.bin_dir = bin_dir;
  return occ::launch::ReportChecks(occ::launch::CheckGraph(graph, o), graph.name);
}

int Supervise(const occ::launch::Graph& graph, const Flags& flags, const std::string& repo_dir,
              const std::string& bin_dir) {
  const std::string run_dir =
      flags.run_dir.empty() ? "out/runs/" + Timestamp() + "-" + graph.name : flags.run_dir;
  fs::create_directories(run_dir);
  occ::launch::SupervisorOptions opt;
  opt.repo_dir = repo_dir;
  opt.bin_dir = bin_dir;
  opt.run_dir = fs::absolute(run_dir).string();
  opt.host = flags.host;
  opt.lcm_url = graph.lcm_url;
  opt.status_period_s = flags.status_s;
  if (!flags.no_record) {
    opt.logger = LcmLogger(bin_dir);
  }
  std::printf("[launch] graph %s, run folder %s, LCM %s%s\n", graph.name.c_str(),
              opt.run_dir.c_str(), graph.lcm_url.c_str(),
              occ::InPrivateNetwork() ? " (private network namespace)" : "");
  occ::launch::Supervisor supervisor(graph, opt);
  return supervisor.Run(occ::InstallStopSignals());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Spawns and supervises an OCC process graph"};
  Flags flags;
  AddFlags(app, &flags);
  CLI11_PARSE(app, argc, argv);
  const std::optional<occ::launch::Graph> graph = LoadGraphWithFlags(flags);
  if (!graph) return 2;
  const std::string bin_dir = SelfDir();
  const std::string repo_dir = RepoDir();
  if (!flags.emit_dir.empty()) return EmitSystemd(*graph, flags, repo_dir, bin_dir);
  if (flags.check) return Check(*graph, flags, repo_dir, bin_dir) ? 0 : 2;
  if (!IsolatedEnough(*graph, flags, argc, argv, bin_dir)) return 2;
  // The user's explicit choice reaches the simulator, which refuses a shared network too.
  if (flags.allow_shared) setenv("OCC_ALLOW_SHARED_NETWORK", "1", 1);
  if (!Check(*graph, flags, repo_dir, bin_dir)) {
    std::fprintf(stderr, "occ_launch: graph %s fails its check: not started\n",
                 graph->name.c_str());
    return 2;
  }
  return Supervise(*graph, flags, repo_dir, bin_dir);
}
