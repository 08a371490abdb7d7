// Wiring of planar control to LCM: OCC_TELEOP and OCC_WHEEL_STATE in, OCC_WHEEL_PLAN out.
//
// Clock: the wheel-state tick is the only clock. A teleop command is stamped on arrival
// with the utime of the newest tick seen (not with teleop_t.utime, which the teleop
// source stamps from its own clock: the wall clock for a gamepad, the tick clock for a
// mission), so staleness is measured in tick time in lockstep simulation and on the robot.
//
// Lockstep with a tick-clock teleop: a mission on --clock ticks answers every wheel-state
// tick with a command stamped with that tick's utime. Once the newest command carries the
// utime of one of the last ticks (the teleop is "tick-locked"), each tick waits until the
// teleop's command for it has arrived, at most teleop_sync_wait_s of wall time, so the
// command a tick uses does not depend on process scheduling: a lockstep run is
// deterministic. A tick that times out is planned with the newest command, counted as
// dropped, and the node stops waiting until the teleop is tick-locked again (a dead
// teleop then goes stale in tick time as usual). Wall-clock sources (gamepad, keyboard)
// never match a tick utime, so they are never waited for.
//
// A tick-locked command can also come before its tick: in a replay the log player sends it
// while the tick still passes through the drivetrain. Such a command (stamped with a tick
// not seen yet, at most kMaxCommandLeadUs ahead) is held until its tick arrives and then
// taken as if it had arrived right after it, so the command a tick uses and its arrival
// stamp do not depend on which of the two came first.
#pragma once

#include <array>
#include <lcm/lcm-cpp.hpp>
#include <optional>
#include <string>

#include "common/node.h"
#include "common/tick_buffer.h"
#include "occ/teleop_t.hpp"
#include "occ/wheel_state_t.hpp"
#include "planar_control/planar_controller.h"

namespace occ::planar {

// How far (tick time) a tick-locked command may lead the newest tick and still be held for
// its tick. A tick-clock teleop leads by the ticks on their way here: milliseconds, or
// seconds when a replay's player runs ahead of a loaded machine's cascade. The simulator's
// and the motor bridge's tick clocks and the wall clock of gamepads and keyboards differ
// by decades, so a stamp further ahead is from another clock and taken on arrival.
inline constexpr int64_t kMaxCommandLeadUs = 10000000;

class PlanarNode {
 public:
  // Subscribes on `lcm`; `lcm` must outlive the node. `queue_capacity`: of each
  // subscription (common/node.h kControlQueue; deeper in a replay).
  PlanarNode(lcm::LCM& lcm, const PlanarConfig& config, int queue_capacity = kControlQueue);
  PlanarNode(const PlanarNode&) = delete;
  PlanarNode& operator=(const PlanarNode&) = delete;

  const HealthCounters& counters() const { return counters_; }

  // Releases a tick whose wait for the teleop has expired at monotonic time `now_us`.
  void OnWall(int64_t now_us);
  // Monotonic time at which OnWall() must run next, or -1 if nothing waits.
  int64_t deadline_us() const { return pending_ ? pending_deadline_us_ : -1; }
  bool waiting() const { return pending_.has_value(); }

 private:
  void OnTeleop(const occ::teleop_t& msg);
  void TakeCommand(const occ::teleop_t& msg);
  void TakeEarlyCommands(int64_t up_to_utime);
  void OnWheelState(const occ::wheel_state_t& msg);
  void Process(const occ::wheel_state_t& tick);
  void LogState(const PlanarOutput& out);

  lcm::LCM& lcm_;
  PlanarController controller_;
  HealthCounters counters_;
  int64_t last_tick_utime_ = -1;       // newest tick received (arrival stamp of commands)
  int64_t processed_tick_utime_ = -1;  // newest tick planned (dt)
  bool IsRecentTick(int64_t utime) const;

  // The last ticks' utimes: a command stamped with one of them comes from a tick clock.
  std::array<int64_t, 16> recent_ticks_{};
  size_t recent_next_ = 0;
  bool teleop_tick_locked_ = false;
  int64_t teleop_stamp_ = -1;  // utime of the newest teleop command
  // Tick-locked commands that came before their tick, by utime: room for kMaxCommandLeadUs
  // at 500 Hz.
  TickBuffer<occ::teleop_t> early_commands_{8192};
  std::optional<occ::wheel_state_t> pending_;
  int64_t pending_deadline_us_ = 0;
  CommandState last_state_ = CommandState::kNone;
  Throttle reject_log_;
  Throttle stale_log_;
};

}  // namespace occ::planar
