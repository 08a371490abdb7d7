// The benchmark's single-process figures (docs/DESIGN.md §7): the stages composed in one
// process, the simulator's physics, the kinematics table build, and the lockstep graph
// run by occ_launch as a multiple of real time.
#pragma once

#include <string>

#include "bench/stats.h"

namespace occ::bench {

// compose::Composition::Answer() per tick (planar -> feedforward -> feedback ->
// drivetrain, LCM types in memory), the simulator stepped apart and not timed. All
// stages on the reference track; `ticks` from its start (0 = to the end).
struct CompositionResult {
  Summary stage_us;           // every tick
  Summary stage_crossing_us;  // ticks with the feedforward on a profile
  int64_t ticks = 0;
  // Two clock reads around nothing, once per tick: the clock's own cost (included above).
  Summary empty_us;
};
CompositionResult BenchComposition(const std::string& repo_dir, int64_t ticks);

// Physics alone, as occ_bench_sim measures it: Simulator::Step at 1 kHz with equal
// targets on the reference track; the median of `repeats` runs of `sim_s` seconds.
struct SimulatorResult {
  double rate_hz = 1000.0;
  double sim_s = 0.0;
  double multiple_cpu = 0.0;   // simulated / CPU seconds (median)
  double multiple_wall = 0.0;  // simulated / wall seconds (median)
};
SimulatorResult BenchSimulator(const std::string& repo_dir, double sim_s, int repeats);

// ConfigurationTable::Build of the reference triangle at 0.1 mm with the robot's r and a,
// over the simulator's range (front 0.1 m before the edge until 0.1 m past).
struct KinematicsResult {
  Summary build_ms;
  int64_t rows = 0;
  double step_mm = 0.1;
};
KinematicsResult BenchKinematics(const std::string& repo_dir, int repeats);

// occ_launch GRAPH --set DURATION_S=duration_s (in this network namespace, recording):
// simulated / wall time between the first and the last OCC_MOTOR_STATE in its log.
struct LockstepResult {
  std::string graph;
  bool ok = false;
  std::string error;
  double sim_s = 0.0, wall_s = 0.0, multiple = 0.0;
  std::string run_dir;
};
LockstepResult BenchLockstep(const std::string& bin_dir, const std::string& graph,
                             const std::string& run_dir, double duration_s);

}  // namespace occ::bench
