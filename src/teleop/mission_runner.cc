#include "teleop/mission_runner.h"

namespace occ::teleop {

MissionStep MissionRunner::Advance(int64_t clock_utime) {
  if (start_utime_ < 0) start_utime_ = clock_utime;
  MissionStep step;
  step.t_s = static_cast<double>(clock_utime - start_utime_) / 1e6;
  step.sample = SampleMission(mission_, step.t_s);
  step.obstacles = scheduler_.Due(step.t_s);
  step.done = step.t_s >= mission_.duration_s() + mission_.end_hold_s;
  return step;
}

}  // namespace occ::teleop
