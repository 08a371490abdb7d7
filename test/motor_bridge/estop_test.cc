// The operator's e-stop in the bridge: it stops all four drives from the next tick,
// latches, and only the source that engaged it can release it; the latch file carries it
// across a restart of the bridge.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "canopen/cia402.h"
#include "common/motor_status.h"
#include "motor_bridge/estop_latch.h"
#include "motor_bridge/motor_bridge.h"
#include "rig.h"

namespace occ::motor_bridge {
namespace {

using testing::Rig;
namespace ms = motor_status;
namespace cia402 = canopen::cia402;

const std::array<double, 4> kSpeeds{100.0, -100.0, -50.0, 50.0};

void Running(Rig& rig) {
  rig.Command(kSpeeds);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  rig.RunUntil([](const MotorState&) { return false; }, 100);
}

bool AllShowEstop(const MotorState& s) {
  for (int32_t bits : s.status) {
    if (!(bits & ms::kEstop) || ms::Usable(bits)) return false;
  }
  return true;
}

// One tick after the e-stop: every drive has been sent a quick stop, is in Quick Stop
// Active and ramps its speed down on its quick-stop deceleration; the next tick's status
// says kEstop on all four.
TEST(MotorBridgeEstop, StopsAllFourDrivesWithinOneTick) {
  Rig rig;
  Running(rig);
  ASSERT_TRUE(rig.bridge.OnEstop("gamepad", true));
  const MotorState s = rig.Step();  // the tick after the action
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(s.status[i] & ms::kEstop) << "drive " << i;
    EXPECT_EQ(rig.emu.drive(i).state(), cia402::State::kQuickStopActive) << "drive " << i;
    EXPECT_LT(std::fabs(rig.emu.drive(i).TargetRadS()), std::fabs(kSpeeds[i])) << "drive " << i;
  }
  const MotorState next = rig.Step();
  EXPECT_TRUE(AllShowEstop(next));
  EXPECT_EQ(rig.bridge.estop().holders(), "gamepad");
}

// Fresh commands do not lift it, nor does a release by another source (counted); the
// holder's own release does, and the drives follow the commands again.
TEST(MotorBridgeEstop, LatchesUntilTheSameSourceReleasesIt) {
  Rig rig;
  Running(rig);
  rig.bridge.OnEstop("gamepad", true);
  rig.RunUntil([](const MotorState&) { return false; }, 500);
  EXPECT_TRUE(AllShowEstop(rig.last));
  for (int i = 0; i < 4; ++i) EXPECT_LT(std::fabs(rig.emu.plant().Read(i).velocity_rad_s), 5.0);

  EXPECT_FALSE(rig.bridge.OnEstop("keyboard", false));
  EXPECT_FALSE(rig.bridge.OnEstop("", false));
  EXPECT_EQ(rig.bridge.estop().refused(), 2);
  rig.RunUntil([](const MotorState&) { return false; }, 200);
  EXPECT_TRUE(AllShowEstop(rig.last));

  EXPECT_TRUE(rig.bridge.OnEstop("gamepad", false));
  EXPECT_FALSE(rig.bridge.estop_engaged());
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  rig.RunUntil([](const MotorState&) { return false; }, 300);
  for (int i = 0; i < 4; ++i) {
    EXPECT_FALSE(rig.last.status[i] & ms::kEstop);
    EXPECT_NEAR(rig.last.velocity_rad_s[i], kSpeeds[i], 0.05 * std::fabs(kSpeeds[i]));
  }
}

// Two operators both engage: it holds until both have released.
TEST(MotorBridgeEstop, EveryHolderMustRelease) {
  Rig rig;
  Running(rig);
  rig.bridge.OnEstop("gamepad", true);
  rig.bridge.OnEstop("cli", true);
  EXPECT_EQ(rig.bridge.estop().holders(), "cli,gamepad");
  EXPECT_TRUE(rig.bridge.OnEstop("gamepad", false));
  rig.RunUntil([](const MotorState&) { return false; }, 200);
  EXPECT_TRUE(AllShowEstop(rig.last));
  EXPECT_TRUE(rig.bridge.OnEstop("cli", false));
  EXPECT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
}

// A name that cannot be a line of the latch file is made printable; the engage holds.
TEST(MotorBridgeEstop, OddSourceNamesStillEngage) {
  Rig rig;
  EXPECT_TRUE(rig.bridge.OnEstop("pad\nx,y", true));
  EXPECT_EQ(rig.bridge.estop().holders(), "pad?x?y");
  EXPECT_TRUE(rig.bridge.OnEstop(std::string(200, 'a'), true));
  EXPECT_EQ(rig.bridge.estop().holder_list().size(), 2u);
  EXPECT_EQ(rig.bridge.estop().holder_list()[0], std::string(64, 'a'));
  EXPECT_TRUE(rig.bridge.OnEstop("pad\nx,y", false));
}

// The latch file: written when engaged, removed when released, read back by a new bridge.
TEST(MotorBridgeEstop, LatchFileCarriesItAcrossARestart) {
  const std::string path = ::testing::TempDir() + "/estop_latch_" + std::to_string(::getpid());
  std::remove(path.c_str());
  EXPECT_TRUE(LoadEstopLatch(path).empty());
  {
    Rig rig;
    rig.bridge.OnEstop("gamepad", true);
    rig.bridge.OnEstop("cli", true);
    SaveEstopLatch(path, rig.bridge.estop().holder_list());
  }
  Rig restarted;
  for (const std::string& h : LoadEstopLatch(path)) restarted.bridge.OnEstop(h, true);
  EXPECT_EQ(restarted.bridge.estop().holders(), "cli,gamepad");
  restarted.Command(kSpeeds);
  restarted.RunUntil([](const MotorState&) { return false; }, 500);
  EXPECT_FALSE(restarted.AllEnabled(restarted.last)) << "a restarted bridge enabled the drives";
  EXPECT_TRUE(AllShowEstop(restarted.last));
  EXPECT_TRUE(restarted.bridge.AllBooted()) << "held drives are still set up (ready)";
  EXPECT_FALSE(restarted.bridge.AllRunning());
  restarted.bridge.OnEstop("cli", false);
  restarted.bridge.OnEstop("gamepad", false);
  SaveEstopLatch(path, restarted.bridge.estop().holder_list());
  EXPECT_FALSE(std::ifstream(path).good()) << "release leaves the latch file";
  EXPECT_THROW(SaveEstopLatch("/proc/no-such-dir/latch", {"cli"}), std::runtime_error);
}

}  // namespace
}  // namespace occ::motor_bridge
