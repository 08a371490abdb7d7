#include "sim/node/announcer.h"

#include <algorithm>

namespace occ::sim {

ObstacleAnnouncer::ObstacleAnnouncer(const Simulator& sim, std::string source,
                                     double angle_error_deg)
    : sim_(sim), source_(std::move(source)), angle_error_deg_(angle_error_deg) {
  edges_ = CornerEdges(sim.path(), sim.robot().geometry.wheel_distance_m);
  announced_.assign(sim.track().obstacles.size(), false);
}

std::vector<occ::obstacle_t> ObstacleAnnouncer::Due(const Truth& truth, int64_t utime,
                                                    int64_t tick_seq) {
  std::vector<occ::obstacle_t> due;
  const auto& obstacles = sim_.track().obstacles;
  for (size_t k = 0; k < obstacles.size(); ++k) {
    const ObstacleAnnouncement& o = obstacles[k];
    if (announced_[k] || o.edge >= static_cast<int>(edges_.size())) continue;
    const double distance = edges_[o.edge].begin_s_m - truth.s_front_m;
    if (distance > o.announce_distance_m) continue;
    occ::obstacle_t m{};
    m.utime = utime;
    m.seq = seq_++;
    m.tick_seq = tick_seq;
    m.source = source_;
    m.kind = o.kind;
    m.gamma_deg = o.gamma_deg + angle_error_deg_;
    m.size_m = o.size_m;
    m.spec = o.kind == "spec" ? o.spec : sim_.track().spec;
    m.distance_m = std::max(0.0, distance);
    m.direction = 1;
    announced_[k] = true;
    due.push_back(m);
  }
  return due;
}

}  // namespace occ::sim
