// Holds messages of one channel by tick seq until the stage consumes the tick.
//
// A stage with two inputs of the same tick (e.g. wheel state k and set-points k) must
// combine the two of tick k, whatever order they arrive in: in a lockstep simulation
// they always come in one order, in a replay or on a loaded machine the next tick's
// wheel state can overtake this tick's set-points. Taking "the latest" would make the
// output depend on timing; taking "the one of this tick" keeps every stage a
// deterministic function of its inputs (replays are identical).
#pragma once

#include <cstdint>
#include <deque>
#include <functional>

namespace occ {

template <class Msg>
class TickBuffer {
 public:
  explicit TickBuffer(size_t capacity = 32) : capacity_(capacity) {}

  // Adds a message; false (and dropped) if its seq is not newer than the last one taken.
  bool Push(int64_t seq, const Msg& msg) {
    if (seq <= taken_seq_ || (!items_.empty() && seq <= items_.back().first)) return false;
    items_.emplace_back(seq, msg);
    if (items_.size() > capacity_) items_.pop_front();
    return true;
  }

  // Hands every buffered message with seq <= `seq` to `use`, oldest first, and forgets
  // them. Returns how many were handed over.
  int TakeUpTo(int64_t seq, const std::function<void(const Msg&)>& use) {
    int n = 0;
    while (!items_.empty() && items_.front().first <= seq) {
      taken_seq_ = items_.front().first;
      use(items_.front().second);
      items_.pop_front();
      ++n;
    }
    return n;
  }

  size_t size() const { return items_.size(); }

 private:
  size_t capacity_;
  int64_t taken_seq_ = INT64_MIN;
  std::deque<std::pair<int64_t, Msg>> items_;
};

}  // namespace occ
