// occ_test_node: a stand-in node for launcher tests. Publishes health like a real
// node (ready after --ready-after-s), and can crash or ignore SIGTERM on demand.
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <fstream>

#include "common/node.h"
#include "common/node_flags.h"

int main(int argc, char** argv) {
  CLI::App app{"Launcher test node"};
  std::string name = "test", url;
  double ready_after_s = 0.0, crash_after_s = -1.0, exit_after_s = -1.0;
  bool ignore_term = false;
  std::string crash_once_file;
  app.add_option("--name", name, "health name");
  app.add_option("--lcm-url", url, "LCM URL");
  app.add_option("--ready-after-s", ready_after_s, "report ready after this long");
  app.add_option("--crash-after-s", crash_after_s, "abort() after this long");
  app.add_option("--exit-after-s", exit_after_s, "exit 0 after this long");
  app.add_option("--crash-once-file", crash_once_file,
                 "crash (after --crash-after-s) only if this file does not exist yet; create it");
  app.add_flag("--ignore-term", ignore_term, "ignore SIGTERM (launcher must SIGKILL)");
  double hang_after_s = -1.0;
  std::string hang_once_file;
  app.add_option("--hang-after-s", hang_after_s,
                 "stop everything (health too) after this long, without exiting");
  app.add_option("--hang-once-file", hang_once_file,
                 "hang (after --hang-after-s) only if this file does not exist yet; create it");
  bool check = false;
  occ::AddCheckFlag(app, &check);
  CLI11_PARSE(app, argc, argv);
  if (check) {
    occ::ReportCheckPassed(name);
    return 0;
  }
  if (!hang_once_file.empty()) {
    if (std::ifstream(hang_once_file).good()) {
      hang_after_s = -1.0;  // second life: run steadily
    } else {
      std::ofstream(hang_once_file) << "hung once\n";
    }
  }
  if (!crash_once_file.empty()) {
    if (std::ifstream(crash_once_file).good()) {
      crash_after_s = -1.0;  // second life: run steadily
    } else {
      std::ofstream(crash_once_file) << "crashed once\n";
    }
  }
  lcm::LCM lcm(occ::ResolveLcmUrl(url));
  occ::HealthCounters counters;
  const int64_t start = occ::MonotonicUs();
  occ::RunOptions opt;
  opt.node_name = name;
  opt.on_idle = [&] {
    const double t = (occ::MonotonicUs() - start) / 1e6;
    counters.ready = t >= ready_after_s;
    counters.state = counters.ready ? "running" : "starting";
    if (crash_after_s >= 0 && t >= crash_after_s) std::abort();
    while (hang_after_s >= 0 && t >= hang_after_s) pause();  // a live lock: silent, alive
  };
  opt.keep_going = [&] {
    return exit_after_s < 0 || (occ::MonotonicUs() - start) / 1e6 < exit_after_s;
  };
  opt.health_period = std::chrono::milliseconds(50);
  if (ignore_term) {
    occ::InstallStopSignals();
    signal(SIGTERM, SIG_IGN);
    while (true) pause();
  }
  return occ::RunNode(lcm, counters, opt);
}
