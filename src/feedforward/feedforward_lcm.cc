#include "feedforward/feedforward_lcm.h"

namespace occ::ff {

Obstacle FromLcm(const occ::obstacle_t& msg) {
  Obstacle o;
  o.source = msg.source;
  o.kind = msg.kind;
  o.gamma_deg = msg.gamma_deg;
  o.size_m = msg.size_m;
  o.spec = msg.spec;
  o.distance_m = msg.distance_m;
  o.direction = msg.direction;
  o.seq = msg.seq;
  o.revises = msg.revises;
  o.revises_seq = msg.revises_seq;
  return o;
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
