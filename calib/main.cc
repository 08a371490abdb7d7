// occ_calibrate: motor constants and the feedback gain from recorded runs (calib/README.md).
//
//   LOG... flat runs (OCC_MOTOR_STATE) --> per-motor Ceres fits ------------.
//          obstacle runs (+ OCC_OBSTACLE, OCC_WHEEL_STATE, OCC_MOTOR_CMD)   |
//                --> fight stiffness G --> kp, ki, margin -------------------+--> calibration YAML
//   (drivetrain and feedback --calibration), markdown report, CSV series for the plots
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <utility>

#include "calib/calibration_file.h"
#include "calib/feedback_fit.h"
#include "calib/motor_fit.h"
#include "calib/run_data.h"
#include "common/config.h"
#include "common/lcm_log.h"
#include "common/share.h"
#include "feedback/feedback_config.h"

namespace {

void Write(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw std::runtime_error(path.string() + ": cannot write");
}

// Runs PYTHON calib/plot_calibration.py DIR; false (and a message) if it fails.
bool Plot(const std::string& python, const std::string& dir) {
  std::fflush(stdout);
  const std::string script = "calib/plot_calibration.py";
  char* argv[] = {const_cast<char*>(python.c_str()), const_cast<char*>(script.c_str()),
                  const_cast<char*>(dir.c_str()), nullptr};
  pid_t pid = -1;
  int status = 0;
  if (posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv, environ) != 0 ||
      waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::cerr << "occ_calibrate: error: the plots failed: " << python << " " << script << " " << dir
              << "\n";
    return false;
  }
  return true;
}

// The command line.
struct Flags {
  std::vector<std::string> logs;
  std::string out = "out/calibration/calibration.yaml",
              robot_file = occ::ResolveShared("config/robot.yaml");
  std::string plot_python, feedback_config = occ::ResolveShared("config/feedback.yaml");
  bool skip_bad = false, quiet = false;
  occ::calib::MotorFitOptions options;
  occ::calib::FeedbackFitOptions fb_options;
};

void AddFlags(CLI::App* app, Flags* f) {
  app->add_option("logs", f->logs, "LCM log files")->required()->check(CLI::ExistingFile);
  app->add_option("--out", f->out, "calibration YAML to write (report and CSV files beside it)");
  app->add_option("--robot", f->robot_file, "robot file: start values, bounds, current noise")
      ->check(CLI::ExistingFile);
  app->add_flag("--skip-bad", f->skip_bad,
                "use a damaged log up to its damage (and say so) instead of stopping");
  app->add_flag("--fit-inertia", f->options.fit_inertia,
                "fit the effective inertia too (biased on flat-ground runs, calib/README.md)");
  app->add_flag("--quiet", f->quiet, "no progress lines while solving");
  app->add_option("--plot-with", f->plot_python,
                  "Python with matplotlib: draw the report's plots (calib/plot_calibration.py, "
                  "from the working directory; ./occ calibrate passes the venv's)");
  app->add_option("--min-speed-rad-s", f->options.min_speed_rad_s,
                  "mechanical windows stay above this motor speed")
      ->check(CLI::Range(1.0, 10000.0));
  app->add_option("--electrical-window-ticks", f->options.electrical_window_ticks,
                  "electrical samples are means over this many ticks (calib/README.md)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app->add_option("--max-samples", f->options.max_electrical_samples,
                  "electrical samples per motor (evenly strided beyond)")
      ->check(CLI::Range(100, 100000000));
  app->add_option("--feedback-config", f->feedback_config,
                  "the feedback's config: its torque filter, behind which the margin is set")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app->add_option("--fb-crossover-rad-s", f->fb_options.crossover_rad_s,
                  "feedback design: loop crossover G kp (default: 1/(3 T_sum) of the loop's "
                  "lags, calib/README.md)")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  app->add_option("--fb-zero-rad-s", f->fb_options.zero_rad_s,
                  "feedback design: PI zero ki/kp (calib/README.md)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
}

// Reads every log (a damaged one up to its damage with --skip-bad) into `inputs` and the runs.
std::vector<occ::calib::RunData> ReadRuns(const Flags& f, occ::calib::CalibrationInputs* inputs) {
  inputs->robot_file = f.robot_file;
  std::vector<occ::calib::RunData> runs;
  for (const std::string& log : f.logs) {
    runs.push_back(occ::calib::ReadRun(log, {f.skip_bad}));
    inputs->logs.push_back(log);
    if (!runs.back().damage.empty()) {
      std::cerr << "occ_calibrate: warning: " << runs.back().damage
                << " (events before it are used: --skip-bad)\n";
      inputs->damaged.push_back(runs.back().damage);
    }
    if (!f.quiet) {
      std::fprintf(stderr, "[calibrate] %s: %zu motor ticks\n", log.c_str(),
                   runs.back().motor.size());
    }
  }
  return runs;
}

// The calibration YAML at `yaml`; the report and the CSV series in `dir` beside it.
void WriteFiles(const std::filesystem::path& yaml, const std::filesystem::path& dir,
                const occ::calib::CalibrationInputs& inputs, const occ::RobotConfig& robot,
                const occ::calib::MotorFitResult* motors, const occ::calib::FeedbackFit* feedback) {
  std::filesystem::create_directories(dir);
  Write(yaml, occ::calib::CalibrationYaml(inputs, robot, motors, feedback));
  Write(dir / "calibration.md", occ::calib::ReportMarkdown(inputs, motors, feedback));
  if (motors) {
    Write(dir / "calibration_electrical.csv", occ::calib::ElectricalCsv(*motors));
    Write(dir / "calibration_mechanical.csv", occ::calib::MechanicalCsv(*motors));
  }
  if (feedback) Write(dir / "calibration_fight.csv", occ::calib::FightCsv(*feedback));
}

// The fitted values on stdout, with why each constant was not fitted.
void PrintSummary(const occ::calib::MotorFitResult* motors,
                  const occ::calib::FeedbackFit* feedback) {
  if (!motors) std::printf("motors: not fitted: every log is an obstacle run (no flat run)\n");
  for (const occ::calib::MotorFit& m :
       motors ? motors->motors : std::vector<occ::calib::MotorFit>{}) {
    std::printf(
        "%s: R %.4g ohm  k_e %.5g V s/rad  b %.3g N m s/rad  tau_c %.3g N m  J %.3g kg m^2\n",
        m.name.c_str(), m.resistance.value, m.back_emf.value, m.viscous.value, m.coulomb.value,
        m.inertia.value);
    for (const occ::calib::Estimate* e : m.All()) {
      if (!e->fitted) std::printf("  %s %s\n", e->key.c_str(), e->note.c_str());
    }
  }
  if (feedback && feedback->fitted) {
    std::printf(
        "feedback: fight stiffness G %.4g +- %.2g N m per m (robot file k/r %.4g); kp %.4g m/s "
        "per N m, ki %.4g, margin %.3g N m (%s)\n",
        feedback->stiffness.value, feedback->stiffness.sigma, feedback->stiffness.nominal,
        feedback->kp_m_s_per_nm, feedback->ki_m_s_per_nm_s, feedback->margin_nm,
        feedback->note.c_str());
  } else if (feedback) {
    std::printf("feedback: %s\n", feedback->note.c_str());
  }
}

// Reads, fits, writes and prints; 1 if the plots fail. Throws on bad input.
int Calibrate(Flags f) {
  f.options.progress = !f.quiet;
  f.fb_options.progress = !f.quiet;
  const auto start = std::chrono::steady_clock::now();
  const occ::RobotConfig robot = occ::LoadRobotConfig(f.robot_file);
  occ::calib::CalibrationInputs inputs;
  std::vector<occ::calib::RunData> runs = ReadRuns(f, &inputs);
  f.fb_options.filter_hz = occ::feedback::LoadConfig(f.feedback_config, robot).filter_hz;
  // Runs over obstacles load the motors through the springs at the edges: the motor
  // models hold on flat ground, so those runs feed the feedback fit only.
  std::vector<occ::calib::RunData> flat, obstacle;
  for (occ::calib::RunData& r : runs) {
    (r.obstacles.empty() ? flat : obstacle).push_back(std::move(r));
  }
  std::optional<occ::calib::MotorFitResult> fit;
  if (!flat.empty()) fit = occ::calib::FitMotors(flat, robot, f.options);
  std::optional<occ::calib::FeedbackFit> fb;
  if (!obstacle.empty()) fb = occ::calib::FitFeedback(obstacle, robot, f.fb_options);
  const occ::calib::MotorFitResult* motors = fit ? &*fit : nullptr;
  const occ::calib::FeedbackFit* feedback = fb ? &*fb : nullptr;
  const std::filesystem::path yaml(f.out);
  const std::filesystem::path dir = yaml.has_parent_path() ? yaml.parent_path() : ".";
  WriteFiles(yaml, dir, inputs, robot, motors, feedback);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  PrintSummary(motors, feedback);
  std::printf("wrote %s (report %s) in %.2f s\n", yaml.c_str(), (dir / "calibration.md").c_str(),
              seconds);
  if (!f.plot_python.empty() && !Plot(f.plot_python, dir.string())) return 1;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Fits each motor's resistance, back-EMF and torque constant and friction (the inertia with "
      "--fit-inertia) from recorded runs without obstacles (lcm-logger logs with "
      "OCC_MOTOR_STATE; the calibration mission config/missions/calibration.yaml gives a good "
      "one), and the feedback gain and margin from runs over obstacles (announcements, wheel "
      "states and motor commands; best recorded with the feedback off). Writes the calibration "
      "YAML that occ_drivetrain and occ_feedback --calibration read, a markdown report and the "
      "CSV series of its plots."};
  Flags flags;
  AddFlags(&app, &flags);
  CLI11_PARSE(app, argc, argv);
  try {
    return Calibrate(flags);
  } catch (const occ::ConfigError& e) {
    std::cerr << "occ_calibrate: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "occ_calibrate: error: " << e.what() << "\n";
    return 1;
  }
}
