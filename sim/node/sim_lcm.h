// LCM conversion of the simulator's readings, ground truth and commands (docs/STYLE.md 3).
#pragma once

#include <array>
#include <cstdint>

#include "common/stage_lcm.h"
#include "occ/motor_state_t.hpp"
#include "occ/sim_truth_t.hpp"
#include "sim/physics/simulator.h"

namespace occ::sim {

occ::motor_state_t ToLcm(const SensorReadings& r);
occ::sim_truth_t ToLcm(const Truth& t, const EnergyBalance& e, int64_t utime_us, int64_t seq);

}  // namespace occ::sim
