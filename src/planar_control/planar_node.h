// Wiring of planar control to LCM: OCC_TELEOP and OCC_WHEEL_STATE in, OCC_WHEEL_PLAN out.
//
// Clock: the wheel-state tick is the only clock. A teleop command is stamped on arrival
// with the utime of the newest tick seen (never with teleop_t.utime, which each source
// stamps from its own clock), so staleness is measured in tick time. A tick whose seq goes
// back, or whose time goes more than kMaxFutureUs back (common/tick_clock.h), starts a new
// epoch; if its time went back, the command timed on the old clock is dropped. So one forged
// far-future tick costs that tick, not every tick until its time is reached.
//
// Join (common/tick_join.h): a command that answers a tick (teleop_t.tick_seq >= 0: a
// mission on the tick clock) belongs to that tick: it is held until its tick arrives and
// taken just before it. While such commands come, each tick waits for its own at most
// teleop_sync_wait_s of wall time, so a lockstep run and its replay plan every tick with
// the same command. Commands tied to no tick (gamepad, keyboard) are taken on arrival and
// never waited for.
#pragma once

#include <lcm/lcm-cpp.hpp>
#include <string>

#include "common/stage.h"
#include "common/tick_join.h"
#include "occ/teleop_t.hpp"
#include "occ/wheel_state_t.hpp"
#include "planar_control/planar_controller.h"

namespace occ::planar {

class PlanarNode : public StageNode {
 public:
  // Subscribes on `lcm`; `lcm` must outlive the node. `queue_capacity`: of each
  // subscription (common/node.h kControlQueue; deeper in a replay).
  PlanarNode(lcm::LCM& lcm, const PlanarConfig& config, int queue_capacity = kControlQueue);

  const HealthCounters& counters() const override { return counters_; }

  // Plans a tick whose wait for its teleop command has expired at monotonic time `now_us`.
  void OnWall(int64_t now_us) override { join_.OnWall(now_us); }
  // Monotonic time at which OnWall() must run next, or -1 if nothing waits.
  int64_t deadline_us() const override { return join_.deadline_us(); }
  bool waiting() const { return join_.waiting() > 0; }
  // Ticks whose time went back (a new epoch), each also logged.
  int64_t new_epochs() const { return new_epochs_; }

 private:
  void OnTeleop(const occ::teleop_t& msg);
  void TakeCommand(const occ::teleop_t& msg);
  void OnWheelState(const occ::wheel_state_t& msg);
  void NewEpoch(const occ::wheel_state_t& msg);
  void Process(const occ::wheel_state_t& tick);
  void LogState(const PlanarOutput& out);

  lcm::LCM& lcm_;
  PlanarController controller_;
  HealthCounters counters_;
  TickJoin<occ::wheel_state_t> join_;
  int64_t last_tick_seq_ = -1;
  int64_t last_tick_utime_ = -1;  // newest tick received (arrival stamp of commands)
  CommandState last_state_ = CommandState::kNone;
  int64_t new_epochs_ = 0;
  Throttle reject_log_;
  Throttle stale_log_;
  Throttle epoch_log_;
};

}  // namespace occ::planar
