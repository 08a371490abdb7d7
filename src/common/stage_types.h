// The values that flow between the control stages, defined once: wheel state (drivetrain
// -> planar control, feedforward, feedback), wheel set-points (planar control ->
// feedforward -> feedback -> drivetrain) and motor commands (drivetrain -> drives). Each
// carries the utime and seq of the motor-state tick it derives from (docs/DESIGN.md §3).
// Wheel order FL=0, FR=1, RR=2, RL=3 (robot_config.h). LCM conversion: stage_lcm.h.
#pragma once

#include <array>
#include <cstdint>

#include "common/robot_config.h"

namespace occ {

// Wheel side, positive = forward for every wheel.
struct WheelState {
  int64_t utime = 0;
  int64_t seq = -1;
  std::array<double, kNumWheels> angle_rad{};  // wheel angle relative to the body
  std::array<double, kNumWheels> speed_m_s{};  // rim speed relative to the body
  std::array<double, kNumWheels> torque_nm{};  // wheel torque from current
  std::array<bool, kNumWheels> valid{};        // false: fault or non-finite data (values 0)
};

// Rim speed set-points, positive = forward; enable false = stop.
struct WheelSetpoints {
  int64_t utime = 0;
  int64_t seq = -1;
  std::array<double, kNumWheels> speed_m_s{};
  bool enable = false;
};

// Motor side, motor sign convention (drivetrain_model.h converts); enable false = the
// drives hold zero speed.
struct MotorCommand {
  int64_t utime = 0;
  int64_t seq = -1;
  std::array<double, kNumWheels> velocity_rad_s{};
  bool enable = false;
};

}  // namespace occ
