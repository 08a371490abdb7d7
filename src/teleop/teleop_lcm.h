// LCM conversion for teleop (docs/STYLE.md 3).
#pragma once

#include <string>

#include "occ/obstacle_t.hpp"
#include "occ/teleop_t.hpp"
#include "teleop/mission.h"

namespace occ::teleop {

// Both tied to no tick (tick_seq -1); a mission on the tick clock sets it.
occ::teleop_t MakeTeleop(int64_t utime, int64_t seq, const std::string& source,
                         double linear_speed_m_s, double angular_speed_rad_s, bool deadman);
occ::obstacle_t ToLcm(const ObstacleAnnouncement& o, int64_t utime, int64_t seq);

}  // namespace occ::teleop
