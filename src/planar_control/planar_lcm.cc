#include "planar_control/planar_lcm.h"

namespace occ::planar {

TeleopCommand FromLcm(const occ::teleop_t& msg) {
  TeleopCommand c;
  c.linear_speed_m_s = msg.linear_speed_m_s;
  c.angular_speed_rad_s = msg.angular_speed_rad_s;
  c.deadman = msg.deadman;
  c.source = msg.source;
  return c;
}

occ::wheel_speeds_t ToLcm(const PlanarOutput& out, int64_t seq, int64_t utime) {
  occ::wheel_speeds_t m{};
  m.utime = utime;
  m.seq = seq;
  m.stage = "plan";
  for (int i = 0; i < kNumWheels; ++i) m.speed_m_s[i] = out.speed_m_s[i];
  m.enable = out.enable;
  return m;
}

}  // namespace occ::planar
