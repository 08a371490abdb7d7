// occ_bench_calibrate: calibration time of a long log (docs/DESIGN.md §7, issue: a 10-minute,
// 4-motor, 500 Hz log in <= 5 s). The log is made here: the simulator on the flat track
// driven through the calibration mission's speed profile (ramps and steps, both ways),
// repeated; its motor ticks are written as OCC_MOTOR_STATE to an LCM log, read back and
// calibrated exactly as occ_calibrate does.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "calib/motor_fit.h"
#include "calib/run_data.h"
#include "common/lcm_log.h"
#include "common/node.h"
#include "drivetrain/drivetrain_model.h"
#include "planar_control/planar_controller.h"
#include "sim/node/sim_lcm.h"
#include "sim/physics/simulator.h"
#include "sim/physics/track.h"
#include "teleop/mission.h"

int main(int argc, char** argv) {
  CLI::App app{"Calibration time of a long simulated log (prints the figures)"};
  double minutes = 10.0, rate_hz = 500.0;
  std::string log_file = "/tmp/occ_bench_calibrate.lcmlog";
  app.add_option("--minutes", minutes, "log length")->check(CLI::Range(0.5, 120.0));
  app.add_option("--rate-hz", rate_hz, "tick rate")->check(CLI::Range(100.0, 2000.0));
  app.add_option("--log", log_file, "where the generated log is written");
  CLI11_PARSE(app, argc, argv);

  const occ::RobotConfig robot = occ::LoadRobotConfig("config/robot.yaml");
  occ::sim::SimOptions options;
  options.tick_s = 1.0 / rate_hz;
  occ::sim::Track track = occ::sim::LoadTrack("sim/tracks/flat.yaml");
  track.start_s_m = -50.0;  // room for the repeated cycles' net travel
  track.end_s_m = 50.0;
  occ::sim::Simulator sim(robot, track, options);
  const occ::teleop::Mission mission = occ::teleop::LoadMission("config/missions/calibration.yaml");
  const double accel =
      occ::planar::LoadPlanarConfig("config/planar_control.yaml", robot).linear_accel_m_s2;
  const int64_t ticks = static_cast<int64_t>(minutes * 60.0 * rate_hz);
  {
    occ::LogWriter log(log_file);
    const occ::drivetrain::DrivetrainModel model = occ::drivetrain::ModelFromRobot(robot);
    const double max_step = accel * options.tick_s;
    double speed = 0.0;  // the mission's speed through planar control's acceleration limit
    for (int64_t k = 0; k < ticks; ++k) {
      const double t = std::fmod(k * options.tick_s, mission.duration_s());
      const double target = occ::teleop::SampleMission(mission, t).linear_speed_m_s;
      speed += std::clamp(target - speed, -max_step, max_step);
      std::array<double, occ::kNumWheels> cmd{};
      for (int i = 0; i < occ::kNumWheels; ++i) {
        cmd[i] = occ::drivetrain::RimSpeedToMotor(speed, i, model);
      }
      const occ::motor_state_t m = occ::sim::ToLcm(sim.Step(cmd));
      log.Write(occ::channel::kMotorState, m.utime, m);
    }
  }
  const auto start = std::chrono::steady_clock::now();
  const occ::calib::RunData run = occ::calib::ReadRun(log_file, {});
  const auto read = std::chrono::steady_clock::now();
  occ::calib::MotorFitOptions fit_options;
  fit_options.progress = false;
  const occ::calib::MotorFitResult fit = occ::calib::FitMotors({run}, robot, fit_options);
  const auto done = std::chrono::steady_clock::now();
  const double read_s = std::chrono::duration<double>(read - start).count();
  const double total_s = std::chrono::duration<double>(done - start).count();
  std::printf("log: %.1f min, %lld ticks at %.0f Hz, 4 motors (%s)\n", minutes,
              static_cast<long long>(ticks), rate_hz, log_file.c_str());
  std::printf("calibration: %.2f s (read %.2f s, fit %.2f s); target <= 5 s: %s\n", total_s, read_s,
              total_s - read_s, total_s <= 5.0 ? "met" : "NOT met");
  for (const occ::calib::MotorFit& m : fit.motors) {
    std::printf("  %s: R %.4g ohm, k_e %.5g V s/rad, %zu samples, %zu windows, %.2f s\n",
                m.name.c_str(), m.resistance.value, m.back_emf.value, m.electrical_samples,
                m.mechanical_windows, m.solve_s);
  }
  std::remove(log_file.c_str());
  return 0;
}
