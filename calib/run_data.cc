#include "calib/run_data.h"

#include <algorithm>
#include <stdexcept>

#include "common/lcm_log.h"
#include "common/node.h"

namespace occ::calib {
namespace {

template <class Msg>
void SortUnique(std::vector<Msg>* v) {
  std::stable_sort(v->begin(), v->end(), [](const Msg& a, const Msg& b) { return a.seq < b.seq; });
  v->erase(
      std::unique(v->begin(), v->end(), [](const Msg& a, const Msg& b) { return a.seq == b.seq; }),
      v->end());
}

}  // namespace

RunData ReadRun(const std::string& file, const ReadOptions& options) {
  RunData run;
  run.file = file;
  // Damage ends the log with --skip-bad (the events before it are used), else throws; a
  // message that does not decode as its channel's type always throws.
  LogReader log(file, options.skip_bad ? LogReader::OnDamage::kEnd : LogReader::OnDamage::kThrow);
  while (const lcm::LogEvent* ev = log.Next()) {
    if (ev->channel == channel::kMotorState) {
      run.motor.push_back(log.Decode<occ::motor_state_t>());
    } else if (ev->channel == channel::kWheelState) {
      run.wheel.push_back(log.Decode<occ::wheel_state_t>());
    } else if (ev->channel == channel::kMotorCmd) {
      run.cmd.push_back(log.Decode<occ::motor_cmd_t>());
    } else if (ev->channel == channel::kObstacle) {
      run.obstacles.push_back(log.Decode<occ::obstacle_t>());
    }
  }
  run.damage = log.damage();
  if (run.motor.empty()) {
    throw std::runtime_error(file + ": no " + std::string(channel::kMotorState) +
                             " messages (is this a recording of the robot or the simulator?)");
  }
  SortUnique(&run.motor);
  SortUnique(&run.wheel);
  SortUnique(&run.cmd);
  return run;
}

}  // namespace occ::calib
