#include "feedback/feedback_lcm.h"

namespace occ::feedback {

WheelState FromLcm(const occ::wheel_state_t& msg) {
  WheelState s;
  s.utime = msg.utime;
  s.seq = msg.seq;
  for (int i = 0; i < 4; ++i) {
    s.speed_m_s[i] = msg.speed_m_s[i];
    s.torque_nm[i] = msg.torque_nm[i];
    s.valid[i] = msg.valid[i];
  }
  return s;
}

Speeds FromLcm(const occ::wheel_speeds_t& msg) {
  Speeds s;
  s.utime = msg.utime;
  s.seq = msg.seq;
  s.enable = msg.enable;
  for (int i = 0; i < 4; ++i) s.speed_m_s[i] = msg.speed_m_s[i];
  return s;
}

occ::wheel_speeds_t ToLcm(const Speeds& speeds) {
  occ::wheel_speeds_t msg{};
  msg.utime = speeds.utime;
  msg.seq = speeds.seq;
  msg.stage = "feedback";
  msg.enable = speeds.enable;
  for (int i = 0; i < 4; ++i) msg.speed_m_s[i] = speeds.speed_m_s[i];
  return msg;
}

occ::feedback_status_t ToLcm(const Status& status, const Speeds& tick, Mode mode) {
  occ::feedback_status_t msg{};
  msg.utime = tick.utime;
  msg.seq = tick.seq;
  msg.mode = mode == Mode::kThesis ? "thesis" : "default";
  msg.active = status.active;
  msg.leader = static_cast<int8_t>(status.leader);
  msg.torque_diff_nm = status.torque_diff_nm;
  msg.correction_m_s = status.correction_m_s;
  return msg;
}

}  // namespace occ::feedback
