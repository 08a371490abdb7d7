// Test rig: the bridge's pure step and the emulator's four drives on one in-memory
// bus, in lockstep (per CAN period: bridge tick, drives answer, plant in 1 ms steps).
#pragma once

#include <cmath>
#include <memory>
#include <optional>

#include "can_emulator/can_emulator.h"
#include "canopen/memory_bus.h"
#include "common/motor_status.h"
#include "common/robot_config.h"
#include "motor_bridge/motor_bridge.h"

namespace occ::motor_bridge::testing {

using can_emulator::CanEmulator;
using can_emulator::DriveParams;
namespace ms = motor_status;

inline std::array<DriveParams, 4> DrivesFor(const MotorBridgeConfig& c) {
  std::array<DriveParams, 4> p;
  for (int i = 0; i < 4; ++i) {
    p[i].node = c.node_ids[i];
    p[i].units = c.units;
  }
  return p;
}

// The bridge's speed limit as the robot file gives it (occ_motor_bridge --robot).
inline MotorBridgeConfig WithRobotLimit(MotorBridgeConfig c) {
  if (c.max_motor_speed_rad_s == 0.0) c.max_motor_speed_rad_s = MaxMotorSpeed(RobotConfig{});
  return c;
}

struct Rig {
  explicit Rig(MotorBridgeConfig c = {}, std::unique_ptr<can_emulator::MotorPlant> plant = nullptr)
      : config(WithRobotLimit(c)),
        bridge_end(bus.Attach()),
        emu_end(bus.Attach()),
        tool_end(bus.Attach()),
        bridge(config, *bridge_end),
        emu(*emu_end, plant ? std::move(plant) : std::make_unique<can_emulator::FirstOrderPlant>(),
            DrivesFor(config)) {
    emu.PowerOn(now_us);
    bridge.Start(now_us);
    emu.ProcessFrames(now_us);
  }
  int64_t period_us() const { return static_cast<int64_t>(1e6 / config.rate_hz); }
  // One CAN period. `bridge_alive` = false: the bridge process is gone.
  MotorState Step(bool bridge_alive = true) {
    MotorState s;
    if (bridge_alive) {
      if (command) bridge.OnCommand(*command, now_us);
      s = bridge.Tick(now_us);
    }
    while (tool_end->Receive()) {
    }
    emu.ProcessFrames(now_us);
    for (int64_t t = 0; t < period_us(); t += 1000) {
      emu.StepPlant(1e-3);
      emu.ProcessFrames(now_us + t + 1000);
    }
    now_us += period_us();
    return s;
  }
  // Steps until `done(state)` or `limit_ms`; returns the elapsed ms, or -1.
  template <class F>
  double RunUntil(F done, double limit_ms, bool bridge_alive = true) {
    const int64_t start = now_us;
    while (now_us - start <= limit_ms * 1000) {
      last = Step(bridge_alive);
      if (done(last)) return (now_us - start) / 1000.0;
    }
    return -1.0;
  }
  // Drives `speeds` until every drive is enabled plus `settle_ms`, then kills the bridge:
  // ms until every plant is below 5 rad/s (5 % of the speed, the drives' end-of-ramp
  // threshold; the simulated encoder resolves about 3 rad/s per ms), or -1.
  double MsToStopAfterTheBridgeDies(std::array<double, 4> speeds, double settle_ms) {
    Command(speeds);
    if (RunUntil([&](const MotorState& s) { return AllEnabled(s); }, 500) < 0) return -1.0;
    RunUntil([](const MotorState&) { return false; }, settle_ms);
    return RunUntil(
        [&](const MotorState&) {
          for (int i = 0; i < 4; ++i) {
            if (std::fabs(emu.plant().Read(i).velocity_rad_s) > 5.0) return false;
          }
          return true;
        },
        300, /*bridge_alive=*/false);
  }
  bool AllEnabled(const MotorState& s) const {
    for (int i = 0; i < 4; ++i) {
      if (!(s.status[i] & ms::kOperationEnabled)) return false;
    }
    return true;
  }
  void Command(std::array<double, 4> v, bool enable = true) {
    MotorCommand c;
    c.velocity_rad_s = v;
    c.enable = enable;
    command = c;
  }

  MotorBridgeConfig config;
  canopen::MemoryBus bus;
  std::unique_ptr<canopen::MemoryEndpoint> bridge_end, emu_end, tool_end;
  MotorBridge bridge;
  CanEmulator emu;
  int64_t now_us = 0;
  std::optional<MotorCommand> command;
  MotorState last;
};

}  // namespace occ::motor_bridge::testing
