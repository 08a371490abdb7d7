#include "common/stage_lcm.h"

namespace occ {

WheelState FromLcm(const occ::wheel_state_t& msg) {
  WheelState w;
  w.utime = msg.utime;
  w.seq = msg.seq;
  for (int i = 0; i < kNumWheels; ++i) {
    w.angle_rad[i] = msg.angle_rad[i];
    w.speed_m_s[i] = msg.speed_m_s[i];
    w.torque_nm[i] = msg.torque_nm[i];
    w.valid[i] = msg.valid[i];
  }
  return w;
}

occ::wheel_state_t ToLcm(const WheelState& w) {
  occ::wheel_state_t msg{};
  msg.utime = w.utime;
  msg.seq = w.seq;
  for (int i = 0; i < kNumWheels; ++i) {
    msg.angle_rad[i] = w.angle_rad[i];
    msg.speed_m_s[i] = w.speed_m_s[i];
    msg.torque_nm[i] = w.torque_nm[i];
    msg.valid[i] = w.valid[i];
  }
  return msg;
}

WheelSetpoints FromLcm(const occ::wheel_speeds_t& msg) {
  WheelSetpoints s;
  s.utime = msg.utime;
  s.seq = msg.seq;
  for (int i = 0; i < kNumWheels; ++i) s.speed_m_s[i] = msg.speed_m_s[i];
  s.enable = msg.enable;
  return s;
}

occ::wheel_speeds_t ToLcm(const WheelSetpoints& s, const char* stage) {
  occ::wheel_speeds_t msg{};
  msg.utime = s.utime;
  msg.seq = s.seq;
  msg.stage = stage;
  for (int i = 0; i < kNumWheels; ++i) msg.speed_m_s[i] = s.speed_m_s[i];
  msg.enable = s.enable;
  return msg;
}

MotorCommand FromLcm(const occ::motor_cmd_t& msg) {
  MotorCommand c;
  c.utime = msg.utime;
  c.seq = msg.seq;
  for (int i = 0; i < kNumWheels; ++i) c.velocity_rad_s[i] = msg.velocity_rad_s[i];
  c.enable = msg.enable;
  return c;
}

occ::motor_cmd_t ToLcm(const MotorCommand& c) {
  occ::motor_cmd_t msg{};
  msg.utime = c.utime;
  msg.seq = c.seq;
  for (int i = 0; i < kNumWheels; ++i) msg.velocity_rad_s[i] = c.velocity_rad_s[i];
  msg.enable = c.enable;
  return msg;
}

}  // namespace occ
