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

WheelSetpoint FromLcm(const occ::wheel_speeds_t& msg) {
  WheelSetpoint s;
  s.utime = msg.utime;
  s.seq = msg.seq;
  for (int i = 0; i < kNumWheels; ++i) s.speed_m_s[i] = msg.speed_m_s[i];
  s.enable = msg.enable;
  return s;
}

occ::wheel_state_t ToLcm(const WheelState& w) {
  occ::wheel_state_t m{};
  m.utime = w.utime;
  m.seq = w.seq;
  for (int i = 0; i < kNumWheels; ++i) {
    m.angle_rad[i] = w.angle_rad[i];
    m.speed_m_s[i] = w.speed_m_s[i];
    m.torque_nm[i] = w.torque_nm[i];
    m.valid[i] = w.valid[i];
  }
  return m;
}

occ::motor_cmd_t ToLcm(const MotorCommand& c) {
  occ::motor_cmd_t m{};
  m.utime = c.utime;
  m.seq = c.seq;
  for (int i = 0; i < kNumWheels; ++i) m.velocity_rad_s[i] = c.velocity_rad_s[i];
  m.enable = c.enable;
  return m;
}

}  // namespace occ::drivetrain
