// occ_bench: the benchmarks of docs/DESIGN.md §7 side by side in one run.
//   in:  config/*.yaml, sim/tracks/reference.yaml, config/graphs/sim*.yaml (--repo)
//   runs: the control nodes and a bare relay chain as separate processes on udpm
//         (interleaved), the stages in-process, the simulator's physics, the
//         kinematics table build, the lockstep graph(s) through occ_launch
//   out: a table on stdout, --out (out/bench/bench.json), child logs beside it
//   Re-executes itself in a private network namespace (docs/DESIGN.md §4) before any LCM.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "bench/in_process.h"
#include "bench/pipeline.h"
#include "bench/report.h"
#include "launcher/isolation.h"

namespace fs = std::filesystem;

namespace {

struct Flags {
  std::string repo = ".";
  std::string out = "out/bench/bench.json";
  std::vector<double> rates_hz = {500.0, 1000.0};
  int ticks = 3000;
  int block_ticks = 250;
  double warmup_s = 0.5;
  int64_t composition_ticks = 0;
  double sim_s = 10.0;
  int sim_repeats = 5;
  int kinematics_repeats = 51;
  double lockstep_s = 20.0;
  std::vector<std::string> lockstep_graphs = {"config/graphs/sim.yaml",
                                              "config/graphs/sim_composed.yaml"};
};

std::string UtcNow() {
  char buf[32];
  const std::time_t t = std::time(nullptr);
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// Returns only if this process may use udpm: it is in a private network namespace.
int EnsureIsolated(int argc, char** argv, const std::string& bin_dir) {
  if (occ::InPrivateNetwork()) return 0;
  if (getenv("OCC_ISOLATED") != nullptr) {
    std::fprintf(stderr, "occ_bench: could not create a private network namespace\n");
    return 2;
  }
  std::vector<std::string> self(argv, argv + argc);
  self[0] = bin_dir + "/occ_bench";
  const std::string why = occ::launch::ReexecIsolated(self);
  std::fprintf(stderr, "occ_bench: %s; refusing to run udpm on the shared network\n", why.c_str());
  return 2;
}

int Run(const Flags& flags, const std::string& bin_dir) {
  const std::string repo = fs::canonical(flags.repo).string();
  if (!fs::exists(repo + "/config/robot.yaml")) {
    std::fprintf(stderr, "occ_bench: --repo %s: no config/robot.yaml there\n", repo.c_str());
    return 2;
  }
  const fs::path out = fs::absolute(flags.out);
  const std::string log_dir = (out.parent_path() / "logs").string();
  fs::create_directories(log_dir);
  occ::bench::Figures f;
  f.machine = occ::bench::ThisMachine();
  f.ticks = flags.ticks;
  f.block_ticks = flags.block_ticks;

  std::printf("[bench] pipeline and relay chain, %d ticks each per rate, logs in %s\n", flags.ticks,
              log_dir.c_str());
  std::fflush(stdout);
  occ::bench::PipelineOptions po;
  po.repo_dir = repo;
  po.bin_dir = bin_dir;
  po.log_dir = log_dir;
  po.rates_hz = flags.rates_hz;
  po.ticks = flags.ticks;
  po.block_ticks = flags.block_ticks;
  po.warmup_s = flags.warmup_s;
  f.pipeline = occ::bench::RunPipelineBench(po);

  std::printf("[bench] in-process stages, simulator, kinematics\n");
  std::fflush(stdout);
  f.composition = occ::bench::BenchComposition(repo, flags.composition_ticks);
  f.simulator = occ::bench::BenchSimulator(repo, flags.sim_s, flags.sim_repeats);
  f.kinematics = occ::bench::BenchKinematics(repo, flags.kinematics_repeats);

  if (flags.lockstep_s > 0) {
    const fs::path cwd = fs::current_path();
    fs::current_path(repo);  // the graphs' ${REPO} is occ_launch's working directory
    for (const std::string& g : flags.lockstep_graphs) {
      if (!fs::exists(g)) continue;
      std::printf("[bench] lockstep graph %s, %g s simulated\n", g.c_str(), flags.lockstep_s);
      std::fflush(stdout);
      const std::string run_dir = (out.parent_path() / fs::path(g).stem()).string();
      f.lockstep.push_back(occ::bench::BenchLockstep(bin_dir, g, run_dir, flags.lockstep_s));
    }
    fs::current_path(cwd);
  }
  f.utc = UtcNow();
  std::ofstream(out) << occ::bench::ToJson(f);
  std::printf("\n%s\nwrote %s\n", occ::bench::ToTable(f).c_str(), out.string().c_str());
  return 0;
}

// An option shown with its default in --help and checked by `check`.
template <typename T>
void AddChecked(CLI::App& app, const std::string& name, T& value, const std::string& help,
                const CLI::Validator& check) {
  app.add_option(name, value, help)->capture_default_str()->check(check);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "OCC benchmarks (docs/DESIGN.md 7): pipeline latency vs a bare LCM relay chain, in-process "
      "stages, simulator and lockstep speed, kinematics build time, CPU/RSS per process. "
      "Runs in a private network namespace."};
  Flags flags;
  AddChecked(app, "--repo", flags.repo, "checkout with config/ and sim/tracks/",
             CLI::ExistingDirectory);
  app.add_option("--out", flags.out, "JSON figures; child logs go to its folder's logs/")
      ->capture_default_str();
  AddChecked(app, "--rates-hz", flags.rates_hz, "tick rates of the latency runs",
             CLI::Range(10.0, 5000.0));
  AddChecked(app, "--ticks", flags.ticks, "measured ticks per chain and rate",
             CLI::Range(10, 1000000));
  AddChecked(app, "--block", flags.block_ticks, "ticks per block; the two chains alternate",
             CLI::Range(10, 100000));
  AddChecked(app, "--warmup-s", flags.warmup_s, "unmeasured ticks per chain and rate [s]",
             CLI::Range(0.0, 60.0));
  AddChecked(app, "--composition-ticks", flags.composition_ticks,
             "in-process ticks on the reference track (0 = to its end)", CLI::NonNegativeNumber);
  AddChecked(app, "--sim-s", flags.sim_s, "simulated seconds per physics run",
             CLI::Range(0.1, 3600.0));
  AddChecked(app, "--sim-repeats", flags.sim_repeats, "physics runs (median)", CLI::Range(1, 1000));
  AddChecked(app, "--kinematics-repeats", flags.kinematics_repeats, "table builds (median)",
             CLI::Range(1, 100000));
  AddChecked(app, "--lockstep-s", flags.lockstep_s,
             "simulated seconds of each lockstep graph run (0 = skip)", CLI::Range(0.0, 3600.0));
  app.add_option("--lockstep-graph", flags.lockstep_graphs,
                 "graphs run in lockstep (relative to --repo; missing ones are skipped)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  const std::string bin_dir = fs::canonical("/proc/self/exe").parent_path().string();
  if (const int rc = EnsureIsolated(argc, argv, bin_dir); rc != 0) return rc;
  try {
    return Run(flags, bin_dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "occ_bench: %s\n", e.what());
    return 1;
  }
}
