// Pipeline latency through separate processes on udpm (docs/DESIGN.md §7), side by side with a
// bare relay chain of the same hop count, in one run.
//
//   tick source --OCC_MOTOR_STATE--> drivetrain --OCC_WHEEL_STATE--> planar_control
//     --OCC_WHEEL_PLAN--> feedforward --OCC_WHEEL_FF--> feedback --OCC_WHEEL_FB-->
//     drivetrain --OCC_MOTOR_CMD (seq of the tick)--> tick source
//   tick source --R0--> relay A --R1--> relay B --R2--> relay C --R3--> relay D --R4-->
//     relay A --R5--> tick source                     (6 hops, 4 processes each)
//
// The tick source also plays the operator (teleop_t every 10 ticks, no tick lock) and
// the obstacle detector: a concave 135° edge is announced 5 mm ahead whenever the
// feedforward is idle, so it is crossing a profile (table lookups, cam) on most ticks.
// Motor positions integrate the commanded speeds. The two chains run on different
// multicast groups and alternate in blocks of ticks, so both see the same machine load.
// Only inside a private network namespace (the caller checks).
#pragma once

#include <string>
#include <vector>

#include "bench/stats.h"

namespace occ::bench {

struct PipelineOptions {
  std::string repo_dir;  // config/*.yaml
  std::string bin_dir;   // occ_drivetrain, ..., occ_bench_relay
  std::string log_dir;   // one log file per child
  std::vector<double> rates_hz = {500.0, 1000.0};
  int ticks = 3000;              // measured ticks per chain and rate
  int block_ticks = 250;         // ticks per block before the other chain's block
  double warmup_s = 0.5;         // per chain and rate, not measured
  double speed_m_s = 0.05;       // teleop's linear speed
  double usage_rate_hz = 500.0;  // CPU/RSS are taken at this rate
};

struct ChainResult {
  Summary latency_us;
  int64_t measured = 0;  // ticks sent while measuring
  int64_t lost = 0;      // of those, no answer by the end of their block
  int64_t holds = 0;     // drivetrain hold commands (pipeline only; not answers)
};

struct ProcessUsage {
  std::string chain, name;
  double cpu_percent = 0.0;  // of one core, over its chain's blocks
  int64_t rss_kb = 0, hwm_kb = 0;
};

struct RateResult {
  double rate_hz = 0.0;
  ChainResult pipeline, relay;
  double p50_ratio = 0.0;             // pipeline p50 / relay p50
  double ff_crossing_fraction = 0.0;  // measured pipeline ticks with the feedforward active
  int64_t announcements = 0;          // since the start (warm-up included)
  std::vector<ProcessUsage> usage;    // only at usage_rate_hz
};

// Throws std::runtime_error if a process cannot be started, dies or never answers.
std::vector<RateResult> RunPipelineBench(const PipelineOptions& options);

}  // namespace occ::bench
