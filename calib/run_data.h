// What the calibration reads from a recorded run: the motor ticks (the bridge's or the
// simulator's OCC_MOTOR_STATE) and, for the feedback gain, the wheel state, the motor
// commands and the obstacle announcements. One RunData per log file.
#pragma once

#include <string>
#include <vector>

#include "occ/motor_cmd_t.hpp"
#include "occ/motor_state_t.hpp"
#include "occ/obstacle_t.hpp"
#include "occ/wheel_state_t.hpp"

namespace occ::calib {

struct RunData {
  std::string file;
  std::vector<occ::motor_state_t> motor;   // by seq, duplicates dropped
  std::vector<occ::wheel_state_t> wheel;   // by seq
  std::vector<occ::motor_cmd_t> cmd;       // by seq
  std::vector<occ::obstacle_t> obstacles;  // in log order (utime: the tick announced at)
  std::string damage;                      // non-empty: the log was cut here (--skip-bad)
};

struct ReadOptions {
  // false: a damaged log throws LogError. true: the events before the damage are used and
  // RunData::damage says where it was.
  bool skip_bad = false;
};

// Reads `file`. Throws LogError naming the file and byte offset (cannot open, damage
// without skip_bad, a channel that does not decode as its type) and std::runtime_error
// if the log has no OCC_MOTOR_STATE at all.
RunData ReadRun(const std::string& file, const ReadOptions& options);

}  // namespace occ::calib
