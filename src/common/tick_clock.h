// Time between a stream's messages, from their own utimes (never the wall clock): the one
// dt policy of every stage.
#pragma once

#include <algorithm>
#include <cstdint>

namespace occ {

class TickClock {
 public:
  // dt is clamped to [0, max_dt_s], so a gap in the ticks cannot jump a stage's state.
  explicit TickClock(double max_dt_s) : max_dt_s_(max_dt_s) {}

  // Seconds since the previous message at `utime` [us]: 0 for the first one, and for one
  // not newer than the previous (a repeat, or a tick source that restarted).
  double Advance(int64_t utime) {
    const double dt_s = last_utime_ < 0 || utime <= last_utime_
                            ? 0.0
                            : std::min(max_dt_s_, 1e-6 * static_cast<double>(utime - last_utime_));
    last_utime_ = utime;
    return dt_s;
  }
  // The next Advance() is a first one again (dt = 0).
  void Restart() { last_utime_ = -1; }

 private:
  double max_dt_s_;
  int64_t last_utime_ = -1;
};

}  // namespace occ
