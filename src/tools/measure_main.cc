// occ_measure: docs/DESIGN.md §8 measures of one recorded simulator run, as JSON.
//   in:  an LCM log (OCC_WHEEL_STATE, OCC_SIM_TRUTH, OCC_MOTOR_STATE, OCC_MOTOR_CMD),
//        the track file it ran on, the robot file
//   out: JSON on stdout (or --out FILE): per edge kind, gamma, edge peak, absolute
//        peak, fight, common-mode part, spring-torque truth, speed error; slip;
//        --series: one CSV row per tick for plots
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>

#include "common/config.h"
#include "common/share.h"
#include "tools/run_measures.h"

int main(int argc, char** argv) {
  CLI::App app{"docs/DESIGN.md §8 measures of a recorded simulator run"};
  std::string log, track, robot_file = occ::ResolveShared("config/robot.yaml"), out, series;
  app.add_option("--log", log, "run.lcmlog of the run")->required()->check(CLI::ExistingFile);
  app.add_option("--track", track, "track file the run used")->required()->check(CLI::ExistingFile);
  app.add_option("--robot", robot_file, "robot file")->check(CLI::ExistingFile);
  app.add_option("--out", out, "write the JSON here instead of stdout");
  app.add_option("--series", series, "also write one CSV row per tick here (for plots)");
  CLI11_PARSE(app, argc, argv);
  try {
    const occ::tools::RunReport report =
        occ::tools::MeasureRun(log, track, occ::LoadRobotConfig(robot_file));
    const std::string json = occ::tools::ToJson(report);
    if (!series.empty()) std::ofstream(series) << occ::tools::SeriesCsv(report);
    if (out.empty()) {
      std::fputs(json.c_str(), stdout);
    } else {
      std::ofstream(out) << json;
    }
  } catch (const occ::ConfigError& e) {
    std::fprintf(stderr, "occ_measure: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "occ_measure: %s\n", e.what());
    return 1;
  }
  return 0;
}
