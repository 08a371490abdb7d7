// The benchmark's figures: the printed table with targets, and out/bench/bench.json.
#pragma once

#include <string>
#include <vector>

#include "bench/in_process.h"
#include "bench/pipeline.h"

namespace occ::bench {

struct Machine {
  int nproc = 0;
  std::string cpu_model, kernel, host;
};
Machine ThisMachine();

struct Figures {
  Machine machine;
  std::string utc;  // when the run ended
  int ticks = 0, block_ticks = 0;
  std::vector<RateResult> pipeline;
  CompositionResult composition;
  SimulatorResult simulator;
  KinematicsResult kinematics;
  std::vector<LockstepResult> lockstep;
};

// One budget of docs/DESIGN.md §7 and whether this run meets it.
struct Target {
  std::string figure;
  double value = 0.0;
  std::string op;  // "<=" or ">="
  double limit = 0.0;
  bool met() const { return op == "<=" ? value <= limit : value >= limit; }
};
std::vector<Target> Targets(const Figures& f);

std::string ToJson(const Figures& f);
std::string ToTable(const Figures& f);

}  // namespace occ::bench
