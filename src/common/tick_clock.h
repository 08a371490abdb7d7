// Time between a stream's messages, from their own utimes (never the wall clock): the one
// dt policy of every stage, and the one bound on how far a message's time may be off the
// newest tick.
#pragma once

#include <algorithm>
#include <cstdint>

namespace occ {

// How far [us, tick clock] a message's time may be off the newest tick. One forged time
// must not wedge a node that keeps the newest one:
//   - a set-point or command more than this ahead of the newest tick answers no tick that
//     exists: it is rejected and counted (taken, every real one after it would be "not
//     newer");
//   - a tick more than this behind the newest starts a new epoch: the tick source
//     restarted (a respawned simulator counts from 0 again), or the newest tick was forged
//     far in the future. The node follows the real stream again instead of refusing it
//     until its time catches up.
// 100 ms: many ticks at any rate the cascade runs at, and far below any forged "future".
inline constexpr int64_t kMaxFutureUs = 100000;

// True if `utime` lies more than kMaxFutureUs ahead of the newest tick (< 0: none yet).
inline bool InFarFuture(int64_t utime, int64_t newest_tick_utime) {
  return newest_tick_utime >= 0 && utime > newest_tick_utime &&
         utime - newest_tick_utime > kMaxFutureUs;
}

// True if a tick at `utime` starts a new epoch: it lies more than kMaxFutureUs behind the
// newest tick (< 0: none yet).
inline bool StartsNewEpoch(int64_t utime, int64_t newest_tick_utime) {
  return newest_tick_utime >= 0 && utime < newest_tick_utime - kMaxFutureUs;
}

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
