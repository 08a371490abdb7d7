// The step both end-to-end calibration tests share (calib_sim_test, calib_feedback_sim_test):
// a run recorded through the launcher's sim graph with feedforward and feedback off (the
// drivetrain fed the plan directly, calib/README.md's recording), then occ_calibrate on
// its log. Needs OCC_BIN_DIR (the build's bin directory) and the repository as the
// working directory.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

namespace occ::calib::e2e {

namespace fs = std::filesystem;

inline int Shell(const std::string& command) {
  std::cerr << "+ " << command << "\n";
  return std::system(command.c_str());
}

// An empty directory under the system's temporary one, named after `prefix` and the pid.
inline fs::path FreshDir(const std::string& prefix) {
  const fs::path dir = fs::temp_directory_path() / (prefix + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Launches config/graphs/sim.yaml into DIR/run (`sets`: further " --set KEY=VALUE"
// arguments: robot file, track, mission), its output in DIR/launch.log, then calibrates
// DIR/run/run.lcmlog into *calibration = DIR/cal/calibration.yaml. Fails fatally (call it
// inside ASSERT_NO_FATAL_FAILURE) naming the launcher's log.
inline void RecordAndCalibrate(const fs::path& dir, const std::string& sets,
                               fs::path* calibration) {
  const std::string bin = OCC_BIN_DIR;
  const fs::path run_dir = dir / "run";
  ASSERT_EQ(
      Shell(bin + "/occ_launch config/graphs/sim.yaml --status-interval-s 0 --run-dir " +
            run_dir.string() + sets +
            " --set FF_ENABLED=false --set FB_ENABLED=false --set DT_INPUT=OCC_WHEEL_PLAN > " +
            (dir / "launch.log").string() + " 2>&1"),
      0)
      << "see " << (dir / "launch.log");
  *calibration = dir / "cal" / "calibration.yaml";
  ASSERT_EQ(Shell(bin + "/occ_calibrate --quiet " + (run_dir / "run.lcmlog").string() + " --out " +
                  calibration->string()),
            0);
}

}  // namespace occ::calib::e2e
