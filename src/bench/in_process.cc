#include "bench/in_process.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <lcm/lcm-cpp.hpp>

#include "bench/children.h"
#include "common/lcm_log.h"
#include "common/node.h"
#include "common/robot_config.h"
#include "compose/composition.h"
#include "kinematics/configuration.h"
#include "occ/motor_state_t.hpp"
#include "sim/physics/run.h"
#include "sim/physics/simulator.h"
#include "sim/physics/track.h"

namespace occ::bench {

namespace {

using Clock = std::chrono::steady_clock;

double Us(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

constexpr const char* kReferenceTrack = "/sim/tracks/reference.yaml";

}  // namespace

CompositionResult BenchComposition(const std::string& repo_dir, int64_t ticks) {
  const compose::Stages all{true, ff::Mode::kExact, true, feedback::Mode::kDefault};
  compose::Composition c(compose::LoadComposeConfig(repo_dir, repo_dir + kReferenceTrack, all));
  std::vector<double> every, crossing, empty;
  for (int64_t k = 0; (ticks <= 0 || k < ticks) && !c.finished(); ++k) {
    const auto t0 = Clock::now();
    const compose::TickRecord& r = c.Answer();
    const auto t1 = Clock::now();
    every.push_back(Us(t1 - t0));
    if (r.ff_status.active) crossing.push_back(every.back());
    c.Advance();
    // The clock's own cost: the same two reads around nothing.
    const auto a = Clock::now();
    const auto b = Clock::now();
    empty.push_back(Us(b - a));
  }
  CompositionResult out;
  out.ticks = static_cast<int64_t>(every.size());
  out.stage_us = Summarize(std::move(every));
  out.stage_crossing_us = Summarize(std::move(crossing));
  out.empty_us = Summarize(std::move(empty));
  return out;
}

SimulatorResult BenchSimulator(const std::string& repo_dir, double sim_s, int repeats) {
  const RobotConfig robot = LoadRobotConfig(repo_dir + "/config/robot.yaml");
  const sim::Track track = sim::LoadTrack(repo_dir + kReferenceTrack);
  SimulatorResult out;
  sim::SimOptions o;  // occ_bench_sim's defaults but the rate
  o.tick_s = 1.0 / out.rate_hz;
  o.max_substep_s = 0.0005;
  o.integrator_order = 2;
  o.seed = 1;
  std::vector<double> cpu_multiple, wall_multiple;
  for (int r = 0; r < repeats; ++r) {
    sim::Simulator s(robot, track, o);
    const auto targets = sim::EqualTargets(robot, track.drive_speed_m_s);
    const int ticks = static_cast<int>(sim_s * out.rate_hz);
    const auto w0 = Clock::now();
    const std::clock_t c0 = std::clock();
    for (int k = 0; k < ticks; ++k) s.Step(targets);
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    const double wall = std::chrono::duration<double>(Clock::now() - w0).count();
    cpu_multiple.push_back(s.time_s() / std::max(cpu, 1e-9));
    wall_multiple.push_back(s.time_s() / std::max(wall, 1e-9));
    out.sim_s = s.time_s();
  }
  out.multiple_cpu = Median(cpu_multiple);
  out.multiple_wall = Median(wall_multiple);
  return out;
}

KinematicsResult BenchKinematics(const std::string& repo_dir, int repeats) {
  const RobotConfig robot = LoadRobotConfig(repo_dir + "/config/robot.yaml");
  const double r = robot.geometry.wheel_radius_m, a = robot.geometry.wheel_distance_m;
  KinematicsResult out;
  const double h = out.step_mm * 1e-3;
  const kin::OffsetPath path(kin::ProfileFromSpec("triangle"), r);
  const double s_end = path.s_last_feature_m() + a + 0.1;
  std::vector<double> ms;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = Clock::now();
    const auto table = kin::ConfigurationTable::Build(path, a, h, -0.1, s_end);
    ms.push_back(1e-3 * Us(Clock::now() - t0));
    out.rows = static_cast<int64_t>(table.rows().size());
  }
  out.build_ms = Summarize(std::move(ms));
  return out;
}

LockstepResult BenchLockstep(const std::string& bin_dir, const std::string& graph,
                             const std::string& run_dir, double duration_s) {
  LockstepResult out;
  out.graph = graph;
  out.run_dir = run_dir;
  std::filesystem::remove_all(run_dir);
  std::filesystem::create_directories(run_dir);
  char duration[32];
  std::snprintf(duration, sizeof(duration), "DURATION_S=%g", duration_s);
  const int rc = RunToCompletion({bin_dir + "/occ_launch", graph, "--status-interval-s", "0",
                                  "--run-dir", run_dir, "--set", duration},
                                 run_dir + "/launch.log");
  if (rc != 0) {
    out.error =
        "occ_launch " + graph + " exited with " + std::to_string(rc) + " (see " + run_dir + ")";
    return out;
  }
  int64_t first_wall = -1, last_wall = -1, first_utime = -1, last_utime = -1;
  try {
    // A damaged tail (the recorder stopped mid-event) ends the run; the ticks before count.
    LogReader log(run_dir + "/run.lcmlog", LogReader::OnDamage::kEnd);
    while (const lcm::LogEvent* e = log.Next()) {
      if (e->channel != channel::kMotorState) continue;
      const auto m = log.Decode<occ::motor_state_t>();
      if (first_wall < 0) {
        first_wall = e->timestamp;
        first_utime = m.utime;
      }
      last_wall = e->timestamp;
      last_utime = m.utime;
    }
  } catch (const LogError& e) {
    out.error = e.what();
    return out;
  }
  if (last_wall <= first_wall) {
    out.error = "fewer than two OCC_MOTOR_STATE messages in " + run_dir + "/run.lcmlog";
    return out;
  }
  out.sim_s = 1e-6 * static_cast<double>(last_utime - first_utime);
  out.wall_s = 1e-6 * static_cast<double>(last_wall - first_wall);
  out.multiple = out.sim_s / out.wall_s;
  out.ok = true;
  return out;
}

}  // namespace occ::bench
