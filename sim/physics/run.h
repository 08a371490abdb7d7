// Open-loop drives of the simulator for tests, the benchmark and the reference run:
// equal set speeds (uncontrolled) or set speeds that follow the exact motor ratio q_m
// from ground truth, recorded into §8 measure samples.
#pragma once

#include <array>
#include <vector>

#include "sim/physics/measures.h"
#include "sim/physics/simulator.h"

namespace occ::sim {

// Wheel torque as the drivetrain computes it from a motor-state current (DESIGN.md §8):
// current x k_t x gear ratio x efficiency (nominal values), positive = forward.
double WheelTorqueFromCurrent(const RobotConfig& robot, int motor, double current_a);

// Every motor at the rim speed `speed_m_s` (motor side, motor sign).
std::array<double, kNumWheels> EqualTargets(const RobotConfig& robot, double speed_m_s);

// Motor targets that follow the geometry exactly at the simulator's true position
// (ground truth, predicted to the middle of the coming tick): each motor's encoder rate
// dpsi_i/dsigma = (ds_i/dsigma)/r + dtheta/dsigma, scaled so that the faster pair turns at
// speed_m_s / r (DESIGN.md §2: the faster pair leads). The ratio is q_m.
std::array<double, kNumWheels> ExactRatioTargets(const Simulator& sim, double speed_m_s);

enum class Drive { kEqual, kExactRatio };

struct RunResult {
  std::vector<MeasureSample> samples;
  std::vector<Truth> truths;                          // one per tick, if requested
  std::array<double, kNumWheels> motor_travel_rad{};  // from the published positions
  double real_distance_m = 0.0;  // net wheel-centre travel along the path (Table D.1's d_real)
  bool finished = false;
  bool stalled = false;  // no forward progress for 5 s
  double wall_s = 0.0;
  double sim_s = 0.0;
};

// Steps until the track is finished, the robot stalls, or max_time_s.
RunResult RunTrack(Simulator* sim, Drive drive, double speed_m_s, double max_time_s,
                   bool keep_truth = false);

}  // namespace occ::sim
