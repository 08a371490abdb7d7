// Joins a node's inputs by tick: the one place where OCC makes runs and replays
// deterministic.
//
// Every control stage is driven by one stream of ticks (motor state for the drivetrain,
// wheel state for planar control, the set-points of the stage before for feedforward and
// feedback), and its other inputs belong to a tick too: they carry the tick's seq (wheel
// state, set-points) or the seq of the tick they answer (teleop_t.tick_seq,
// obstacle_t.tick_seq). A stage must combine tick k with the inputs of tick k, whatever
// order the messages arrive in: in a lockstep simulation they come in one order, in a
// replay (the log player has no back-pressure) or on a loaded machine in another. Taking
// "the latest" would make a stage's output depend on scheduling; TickJoin hands it the
// inputs of its tick, so a stage is a deterministic function of its inputs.
//
// The policy, the same for every node:
//   - early input (its tick not handled yet): held, and handed over just before its tick;
//   - late input (its tick already handled), or input tied to no tick (seq < 0, a
//     wall-clock source): handed over at once;
//   - one input stream may be *required*: while the join is in sync, a tick waits until
//     the required input for it has come (with `lag` 1: the input answering the tick
//     handled before it), at most `wait_s` of wall time;
//   - missing: a tick whose wait expires is handled without it, counted, and the join
//     leaves sync until a required input for the newest handled tick comes (a dead
//     upstream then costs one wait, not one per tick); an untied required input also
//     leaves sync. With queue_ticks false a newer tick releases a waiting one at once
//     (its input is lost): for stages whose ticks come through the cascade. With
//     queue_ticks true newer ticks queue behind it and are handled in order: for the
//     drivetrain, whose ticks come from outside (a bridge, a simulator, a log player
//     that runs ahead after a stall);
//   - restarted: a tick whose seq is not newer than the last handled one starts a new
//     epoch (the tick source restarted and counts from its beginning): what waits is
//     handled, held inputs are dropped (counted), sync starts over.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>

namespace occ {

struct TickJoinOptions {
  // How long (wall clock) a tick waits for its required input; < 0: no deadline (it waits
  // until the input or a newer tick comes); 0: never waits.
  double wait_s = 0.0;
  int lag = 0;               // tick k needs the required input of tick k (0) or of k-1 (1)
  bool queue_ticks = false;  // see above
  bool synced_at_start = true;
  size_t max_held = 8192;  // inputs held for ticks not seen yet; older ones are dropped
};

struct TickJoinCounters {
  int64_t missing = 0;   // ticks handled without their required input
  int64_t dropped = 0;   // held inputs dropped (overflow, new epoch)
  int64_t restarts = 0;  // new tick epochs
};

// Why a tick was handled without its required input.
enum class Missing { kTimedOut, kSuperseded, kNewEpoch };
const char* ToString(Missing why);

template <class Tick>
class TickJoin {
 public:
  // `handle_tick` runs once per tick, in order, after the inputs held for it. `on_missing`
  // (optional) hears of each tick handled without its required input, before it is.
  TickJoin(const TickJoinOptions& options, std::function<void(const Tick&)> handle_tick,
           std::function<void(int64_t seq, Missing why)> on_missing = nullptr)
      : options_(options),
        handle_tick_(std::move(handle_tick)),
        on_missing_(std::move(on_missing)),
        synced_(options.synced_at_start) {}

  // A tick with its seq. `now_us`: monotonic time (for the wait's deadline).
  void AddTick(const Tick& tick, int64_t seq, int64_t now_us);
  // An input of tick `seq` (< 0: of no tick); `deliver` runs when that tick is handled, or
  // at once. `required`: from the required stream.
  void AddInput(int64_t seq, bool required, std::function<void()> deliver, int64_t now_us);
  // Handles a waiting tick whose deadline has passed at `now_us`.
  void OnWall(int64_t now_us);

  // Monotonic time at which OnWall() must run next, or -1 if no tick waits on a deadline.
  int64_t deadline_us() const {
    return waiting_.empty() || options_.wait_s < 0.0 ? -1 : deadline_us_;
  }
  size_t waiting() const { return waiting_.size(); }
  bool synced() const { return synced_; }
  const TickJoinCounters& counters() const { return counters_; }

 private:
  struct Waiting {
    Tick tick;
    int64_t seq;
  };
  bool Ready(int64_t seq) const;
  void Release(int64_t now_us);
  void Handle(const Waiting& w);
  void HandleMissing(Missing why);
  void NewEpoch();
  void Arm(int64_t now_us) { deadline_us_ = now_us + static_cast<int64_t>(1e6 * options_.wait_s); }

  TickJoinOptions options_;
  std::function<void(const Tick&)> handle_tick_;
  std::function<void(int64_t, Missing)> on_missing_;
  bool synced_;
  int64_t handled_seq_ = -1;   // newest tick handled (-1: none in this epoch)
  int64_t required_seq_ = -1;  // newest required input of this epoch
  std::deque<Waiting> waiting_;
  int64_t deadline_us_ = 0;                             // of the front of waiting_
  std::multimap<int64_t, std::function<void()>> held_;  // by tick seq, in arrival order
  TickJoinCounters counters_;
};

template <class Tick>
bool TickJoin<Tick>::Ready(int64_t seq) const {
  if (!synced_ || options_.wait_s == 0.0) return true;
  if (options_.lag > 0) return handled_seq_ < 0 || required_seq_ >= handled_seq_;
  return required_seq_ >= seq;
}

template <class Tick>
void TickJoin<Tick>::AddTick(const Tick& tick, int64_t seq, int64_t now_us) {
  const int64_t newest = waiting_.empty() ? handled_seq_ : waiting_.back().seq;
  if (newest >= 0 && seq <= newest) {
    // The old epoch's ticks first, without their inputs.
    while (!waiting_.empty()) HandleMissing(Missing::kNewEpoch);
    NewEpoch();
  }
  // A newer tick: the input the waiting one needs is lost.
  if (!waiting_.empty() && !options_.queue_ticks) HandleMissing(Missing::kSuperseded);
  if (waiting_.empty()) Arm(now_us);
  waiting_.push_back({tick, seq});
  Release(now_us);
}

template <class Tick>
void TickJoin<Tick>::AddInput(int64_t seq, bool required, std::function<void()> deliver,
                              int64_t now_us) {
  if (seq < 0 || seq <= handled_seq_) {
    deliver();
  } else {
    held_.emplace(seq, std::move(deliver));
    if (held_.size() > options_.max_held) {
      held_.erase(held_.begin());
      ++counters_.dropped;
    }
  }
  if (!required) return;
  if (seq < 0) {
    synced_ = false;  // an untied source (wall clock) is never waited for
  } else {
    if (seq > required_seq_) required_seq_ = seq;
    if (!synced_ && options_.wait_s != 0.0 && seq >= handled_seq_) synced_ = true;  // caught up
  }
  Release(now_us);
}

template <class Tick>
void TickJoin<Tick>::OnWall(int64_t now_us) {
  if (waiting_.empty() || options_.wait_s < 0.0 || now_us < deadline_us_) return;
  synced_ = false;
  HandleMissing(Missing::kTimedOut);
  Release(now_us);
}

template <class Tick>
void TickJoin<Tick>::Release(int64_t now_us) {
  while (!waiting_.empty() && Ready(waiting_.front().seq)) {
    const Waiting w = waiting_.front();
    waiting_.pop_front();
    Handle(w);
    Arm(now_us);
  }
}

template <class Tick>
void TickJoin<Tick>::Handle(const Waiting& w) {
  handled_seq_ = w.seq;
  while (!held_.empty() && held_.begin()->first <= w.seq) {
    const std::function<void()> deliver = std::move(held_.begin()->second);
    held_.erase(held_.begin());
    deliver();
  }
  handle_tick_(w.tick);
}

template <class Tick>
void TickJoin<Tick>::HandleMissing(Missing why) {
  const Waiting w = waiting_.front();
  waiting_.pop_front();
  ++counters_.missing;
  if (on_missing_) on_missing_(w.seq, why);
  Handle(w);
}

template <class Tick>
void TickJoin<Tick>::NewEpoch() {
  ++counters_.restarts;
  counters_.dropped += static_cast<int64_t>(held_.size());
  held_.clear();
  handled_seq_ = -1;
  required_seq_ = -1;
  synced_ = options_.synced_at_start;
}

}  // namespace occ
