// Wiring of planar control to LCM: OCC_TELEOP and OCC_WHEEL_STATE in, OCC_WHEEL_PLAN out.
//
// Clock: the wheel-state tick is the only clock. A teleop command is stamped on arrival
// with the utime of the newest tick seen (not with teleop_t.utime, which the teleop
// source stamps from its own clock: the wall clock for a gamepad, the tick clock for a
// mission), so staleness is measured in tick time in lockstep simulation and on the robot.
#pragma once

#include <lcm/lcm-cpp.hpp>
#include <string>

#include "common/node.h"
#include "occ/teleop_t.hpp"
#include "occ/wheel_state_t.hpp"
#include "planar_control/planar_controller.h"

namespace occ::planar {

class PlanarNode {
 public:
  // Subscribes on `lcm`; `lcm` must outlive the node.
  PlanarNode(lcm::LCM& lcm, const PlanarConfig& config);
  PlanarNode(const PlanarNode&) = delete;
  PlanarNode& operator=(const PlanarNode&) = delete;

  const HealthCounters& counters() const { return counters_; }

 private:
  void OnTeleop(const occ::teleop_t& msg);
  void OnWheelState(const occ::wheel_state_t& msg);
  void LogState(CommandState state);

  lcm::LCM& lcm_;
  PlanarController controller_;
  HealthCounters counters_;
  int64_t last_tick_utime_ = -1;
  CommandState last_state_ = CommandState::kNone;
  Throttle reject_log_;
  Throttle stale_log_;
};

}  // namespace occ::planar
