// LCM conversion of the simulator's readings, ground truth and commands (docs/STYLE.md 3).
#pragma once

#include <array>
#include <cstdint>

#include "occ/motor_cmd_t.hpp"
#include "occ/motor_state_t.hpp"
#include "occ/sim_truth_t.hpp"
#include "sim/physics/simulator.h"

namespace occ::sim {

struct MotorCommand {
  int64_t seq = -1;
  std::array<double, kNumWheels> velocity_rad_s{};  // motor side, motor sign
  bool enable = false;
};

occ::motor_state_t ToLcm(const SensorReadings& r);
occ::sim_truth_t ToLcm(const Truth& t, const EnergyBalance& e, int64_t utime_us, int64_t seq);
MotorCommand FromLcm(const occ::motor_cmd_t& m);

}  // namespace occ::sim
