// The bridge against the emulator's drives whose motors run on the simulator physics
// (robot on a flat plate): the full robot behind real CiA 402 frames.
#include <gtest/gtest.h>

#include <cmath>

#include "can_emulator/physics_plant.h"
#include "rig.h"

namespace occ::motor_bridge {
namespace {

using testing::Rig;
namespace ms = motor_status;

std::unique_ptr<can_emulator::MotorPlant> Physics() {
  return std::make_unique<can_emulator::PhysicsPlant>("config/robot.yaml", "", 1e-3);
}

// All wheels forward at 100 rad/s motor speed (motor signs +, -, -, +): 11 mm/s rim.
const std::array<double, 4> kForward{100.0, -100.0, -100.0, 100.0};

TEST(MotorBridgePhysics, DrivesEnableAndTheRobotFollowsTheCommandedSpeed) {
  Rig rig({}, Physics());
  rig.Command(kForward);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  rig.RunUntil([](const MotorState&) { return false; }, 500);
  const MotorState start = rig.last;
  rig.RunUntil([](const MotorState&) { return false; }, 200);
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(ms::Usable(rig.last.status[i])) << i;
    EXPECT_NEAR(rig.last.velocity_rad_s[i], kForward[i], 0.05 * 100.0) << i;
    // 200 ms at 100 rad/s = 20 rad of encoder travel, in the commanded direction.
    EXPECT_NEAR(
        (rig.last.position_rad[i] - start.position_rad[i]) * std::copysign(1.0, kForward[i]), 20.0,
        2.0)
        << i;
    EXPECT_GT(std::fabs(rig.last.current_a[i]), 0.0) << i;  // rolling resistance needs torque
    EXPECT_GT(std::fabs(rig.last.voltage_v[i]), 1.0) << i;  // back-EMF at 100 rad/s: 1.34 V
  }
}

TEST(MotorBridgePhysics, DrivesStopWithin100msWhenTheBridgeDies) {
  Rig rig({}, Physics());
  const double ms_stop = rig.MsToStopAfterTheBridgeDies(kForward, 300);
  ASSERT_GE(ms_stop, 0);
  EXPECT_LE(ms_stop, 100.0);
}

// Commands stop (the drivetrain died): the watchdog zeroes the targets after watchdog_ms
// and the drives brake the robot, from the thesis' drive speed, 20 mm/s (176 rad/s).
TEST(MotorBridgePhysics, DrivesStopWithin100msWhenCommandsStop) {
  Rig rig({}, Physics());
  const double w = 0.02 / 0.03 * 264.0;
  rig.Command({w, -w, -w, w});
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  rig.RunUntil([](const MotorState&) { return false; }, 1000);
  for (int i = 0; i < 4; ++i) ASSERT_NEAR(std::fabs(rig.last.velocity_rad_s[i]), w, 0.02 * w) << i;
  rig.command.reset();
  const double ms_stop = rig.RunUntil(
      [&](const MotorState&) {
        for (int i = 0; i < 4; ++i) {
          if (std::fabs(rig.emu.plant().Read(i).velocity_rad_s) > 5.0) return false;
        }
        return true;
      },
      300);
  ASSERT_GE(ms_stop, 0);
  EXPECT_LE(ms_stop, 100.0);
}

}  // namespace
}  // namespace occ::motor_bridge
