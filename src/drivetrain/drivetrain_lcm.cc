#include "drivetrain/drivetrain_lcm.h"

#include <algorithm>
#include <iterator>

namespace occ::drivetrain {

MotorState FromLcm(const occ::motor_state_t& msg) {
  MotorState m;
  m.utime = msg.utime;
  m.seq = msg.seq;
  std::copy(std::begin(msg.position_rad), std::end(msg.position_rad), m.position_rad.begin());
  std::copy(std::begin(msg.velocity_rad_s), std::end(msg.velocity_rad_s), m.velocity_rad_s.begin());
  std::copy(std::begin(msg.current_a), std::end(msg.current_a), m.current_a.begin());
  std::copy(std::begin(msg.status), std::end(msg.status), m.status.begin());
  return m;
}

}  // namespace occ::drivetrain
