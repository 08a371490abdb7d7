// The track's obstacle announcements, made where the simulated robot is: the simulator
// node publishes them, the in-process composition hands them to feedforward.
#pragma once

#include <string>
#include <vector>

#include "occ/obstacle_t.hpp"
#include "sim/physics/measures.h"
#include "sim/physics/simulator.h"

namespace occ::sim {

class ObstacleAnnouncer {
 public:
  // `source`: obstacle_t.source ("track:<file>"); `angle_error_deg` is added to every
  // announced interior angle (an operator's or detector's error, robustness runs).
  ObstacleAnnouncer(const Simulator& sim, std::string source, double angle_error_deg = 0.0);

  // The announcements due at the tick `tick_seq` (utime `utime`), each once: those whose
  // edge is no farther ahead of the front wheel centre than the track's announce distance.
  std::vector<occ::obstacle_t> Due(const Truth& truth, int64_t utime, int64_t tick_seq);

 private:
  const Simulator& sim_;
  std::string source_;
  double angle_error_deg_;
  std::vector<EdgeSpan> edges_;
  std::vector<bool> announced_;
  int64_t seq_ = 0;
};

}  // namespace occ::sim
