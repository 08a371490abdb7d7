// The simulator behind the motor bridge's LCM interface (docs/DESIGN.md §3).
//
//   OCC_MOTOR_CMD (seq k) --> Simulator::Step --> OCC_MOTOR_STATE (seq k+1)
//                                             --> OCC_SIM_TRUTH, OCC_OBSTACLE (track), OCC_HEALTH
//   OCC_ESTOP: as the motor bridge, latched per source (common/estop.h): while engaged the
//   simulated drives hold zero speed and report kEstop, not Operation Enabled
// lockstep: tick k+1 is computed only when the command for tick k arrives (or after a
// reported, counted timeout, keeping the last command). realtime: one tick per period of
// the wall clock with the newest command, zero targets once it is older than watchdog_s.
#pragma once

#include <atomic>
#include <chrono>
#include <lcm/lcm-cpp.hpp>
#include <string>
#include <vector>

#include "common/estop.h"
#include "common/node.h"
#include "occ/estop_t.hpp"
#include "sim/node/announcer.h"
#include "sim/node/sim_lcm.h"
#include "sim/physics/simulator.h"

namespace occ::sim {

enum class Mode { kRealtime, kLockstep };

struct SimNodeOptions {
  Mode mode = Mode::kRealtime;
  double duration_s = 0.0;  // simulated seconds; 0 = until the track's end is reached
  bool announce_obstacles = true;
  std::chrono::milliseconds lockstep_timeout{1000};
  // realtime: a command answering a tick older than this sets every target to 0 and
  // reports kCommandStale, as the motor bridge's watchdog does (lockstep keeps waiting).
  double watchdog_s = 0.020;
  std::string track_name;  // for obstacle_t.source ("track:<file>")
};

class SimNode {
 public:
  SimNode(lcm::LCM* lcm, Simulator* sim, const SimNodeOptions& options);
  // Runs until `stop`, the duration or the track's end. Returns the exit code.
  int Run(const std::atomic<bool>& stop);
  const HealthCounters& counters() const { return counters_; }
  int64_t timeouts() const { return timeouts_; }

 private:
  // A command is taken if it answers a published tick not older than the newest answered
  // one; one for a tick not published yet is rejected, an older one counted stale.
  void OnCommand(const occ::motor_cmd_t& msg);
  void OnEstop(const occ::estop_t& msg);
  void Refuse(const MotorCommand& c, const std::string& why);
  void PublishTick();
  void PublishHealth(bool force);
  bool Done() const;
  bool WaitForCommand(int64_t seq, const std::atomic<bool>& stop);

  lcm::LCM* lcm_;
  Simulator* sim_;
  SimNodeOptions options_;
  HealthCounters counters_;
  MotorCommand command_;  // newest accepted command
  int64_t timeouts_ = 0;
  ObstacleAnnouncer announcer_;
  int64_t next_health_us_ = 0;
  Throttle log_throttle_;
  Estop estop_;
  bool command_stale_ = false;  // realtime watchdog: the newest command is too old
};

}  // namespace occ::sim
