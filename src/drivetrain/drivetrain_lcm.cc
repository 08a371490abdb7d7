#include "drivetrain/drivetrain_lcm.h"

namespace occ::drivetrain {

MotorState FromLcm(const occ::motor_state_t& msg) {
  MotorState m;
  m.utime = msg.utime;
  m.seq = msg.seq;
  for (int i = 0; i < kNumWheels; ++i) {
    m.position_rad[i] = msg.position_rad[i];
    m.velocity_rad_s[i] = msg.velocity_rad_s[i];
    m.current_a[i] = msg.current_a[i];
    m.status[i] = msg.status[i];
  }
  return m;
}

}  // namespace occ::drivetrain
