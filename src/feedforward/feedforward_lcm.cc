#include "feedforward/feedforward_lcm.h"

namespace occ::ff {

WheelSpeeds FromLcm(const occ::wheel_speeds_t& msg) {
  WheelSpeeds s;
  for (int i = 0; i < 4; ++i) s.speed_m_s[i] = msg.speed_m_s[i];
  s.enable = msg.enable;
  return s;
}

WheelState FromLcm(const occ::wheel_state_t& msg) {
  WheelState s;
  for (int i = 0; i < 4; ++i) {
    s.angle_rad[i] = msg.angle_rad[i];
    s.speed_m_s[i] = msg.speed_m_s[i];
    s.valid[i] = msg.valid[i];
  }
  return s;
}

Obstacle FromLcm(const occ::obstacle_t& msg) {
  Obstacle o;
  o.source = msg.source;
  o.kind = msg.kind;
  o.gamma_deg = msg.gamma_deg;
  o.size_m = msg.size_m;
  o.spec = msg.spec;
  o.distance_m = msg.distance_m;
  o.direction = msg.direction;
  return o;
}

occ::wheel_speeds_t ToLcm(const WheelSpeeds& s, int64_t seq, int64_t utime) {
  occ::wheel_speeds_t m{};
  m.utime = utime;
  m.seq = seq;
  m.stage = "feedforward";
  for (int i = 0; i < 4; ++i) m.speed_m_s[i] = s.speed_m_s[i];
  m.enable = s.enable;
  return m;
}

occ::feedforward_status_t ToLcm(const Status& s, int64_t seq, int64_t utime) {
  occ::feedforward_status_t m{};
  m.utime = utime;
  m.seq = seq;
  m.mode = s.mode;
  m.active = s.active;
  m.phase = s.phase;
  m.leader = static_cast<int8_t>(s.leader);
  m.s_front_m = s.s_front_m;
  m.s_rear_m = s.s_rear_m;
  m.q_motor = s.q_motor;
  m.q_motor_profile = s.q_motor_profile;
  m.cam_error_m = s.cam_error_m;
  return m;
}

}  // namespace occ::ff
