#include "teleop/teleop_lcm.h"

namespace occ::teleop {

occ::teleop_t MakeTeleop(int64_t utime, int64_t seq, const std::string& source,
                         double linear_speed_m_s, double angular_speed_rad_s, bool deadman) {
  occ::teleop_t m{};
  m.utime = utime;
  m.seq = seq;
  m.tick_seq = -1;
  m.source = source;
  m.linear_speed_m_s = linear_speed_m_s;
  m.angular_speed_rad_s = angular_speed_rad_s;
  m.deadman = deadman;
  return m;
}

occ::obstacle_t ToLcm(const ObstacleAnnouncement& o, int64_t utime, int64_t seq) {
  occ::obstacle_t m{};
  m.utime = utime;
  m.seq = seq;
  m.tick_seq = -1;
  m.source = o.source;
  m.kind = o.kind;
  m.gamma_deg = o.gamma_deg;
  m.size_m = o.size_m;
  m.spec = o.spec;
  m.distance_m = o.distance_m;
  m.direction = static_cast<int8_t>(o.direction);
  return m;
}

}  // namespace occ::teleop
