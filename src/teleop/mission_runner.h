// Plays a mission against a clock given in microseconds: the first call is mission
// time 0. With --clock ticks the node feeds it the utime of every wheel-state tick, so
// the mission follows the simulator's lockstep time; with --clock wall, a timer.
#pragma once

#include <cstdint>
#include <vector>

#include "teleop/mission.h"

namespace occ::teleop {

struct MissionStep {
  double t_s = 0.0;  // mission time
  MissionSample sample;
  std::vector<ObstacleAnnouncement> obstacles;  // due at this step
  bool done = false;  // past the last segment plus end_hold_s: stop publishing, exit
};

class MissionRunner {
 public:
  explicit MissionRunner(const Mission& mission) : mission_(mission), scheduler_(mission_) {}
  MissionStep Advance(int64_t clock_utime);
  const Mission& mission() const { return mission_; }

 private:
  Mission mission_;
  ObstacleScheduler scheduler_;
  int64_t start_utime_ = -1;
};

}  // namespace occ::teleop
