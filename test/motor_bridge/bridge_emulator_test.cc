// The bridge's pure step against the emulator's four CiA 402 drives on the in-memory
// bus, with the first-order plant: boot, cyclic exchange, watchdog, supervision.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "can_emulator/can_emulator.h"
#include "canopen/codec.h"
#include "canopen/memory_bus.h"
#include "canopen/pdo.h"
#include "common/motor_status.h"
#include "motor_bridge/motor_bridge.h"
#include "motor_bridge/motor_bridge_config.h"
#include "rig.h"

namespace occ::motor_bridge {
namespace {

using canopen::CanFrame;
using testing::Rig;
namespace ms = motor_status;
namespace cia402 = canopen::cia402;

const std::array<double, 4> kSpeeds{100.0, -100.0, -50.0, 50.0};

TEST(MotorBridgeBoot, AllFourDrivesReachOperationEnabledInCyclicSyncVelocity) {
  Rig rig;
  const double ms = rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500);
  ASSERT_GE(ms, 0) << "not all drives enabled";
  EXPECT_LT(ms, 200);
  EXPECT_TRUE(rig.bridge.AllRunning());
  for (int i = 0; i < 4; ++i) {
    const auto& od = rig.emu.drive(i).od();
    EXPECT_EQ(od.Get(cia402::kModesOfOperation, 0), 9u) << i;
    EXPECT_EQ(od.Get(canopen::kTpdoMap, 0), 3u);
    EXPECT_EQ(od.Get(canopen::kTpdoMap, 2), 0x606C0020u);
    EXPECT_EQ(od.Get(canopen::kRpdoMap, 2), 0x60FF0020u);
    EXPECT_EQ(od.Get(canopen::kCommCyclePeriod, 0), 2000u);
    EXPECT_EQ(od.Get(canopen::kConsumerHeartbeat, 1), (127u << 16) | 30u);
    EXPECT_EQ(od.Get(canopen::kProducerHeartbeat, 0), 20u);
    EXPECT_EQ(rig.emu.drive(i).nmt(), canopen::NmtState::kOperational);
    EXPECT_EQ(rig.bridge.status().drives[i].sdo_failure, "");
  }
  // The bridge's first frame was NMT reset communication to all nodes.
  const auto first_nmt = std::find_if(rig.bus.log().begin(), rig.bus.log().end(),
                                      [](const CanFrame& f) { return f.id == 0x000; });
  ASSERT_NE(first_nmt, rig.bus.log().end());
  EXPECT_EQ(first_nmt->data[0], 0x82);
  EXPECT_EQ(first_nmt->data[1], 0);
}

TEST(MotorBridgeCycle, EveryTickIsSyncPlusOneRpdoPerDriveAndStateSeqCounts) {
  Rig rig;
  rig.Command(kSpeeds);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  const int64_t seq0 = rig.last.seq;
  rig.bus.ClearLog();
  const MotorState s = rig.Step();
  EXPECT_EQ(s.seq, seq0 + 1);
  int rpdos = 0, syncs = 0, tpdo1 = 0, tpdo2 = 0;
  for (const CanFrame& f : rig.bus.log()) {
    const uint32_t fc = canopen::FunctionCode(f.id);
    if (f.id == 0x080) ++syncs;
    if (fc == canopen::cob::kRpdo1) {
      ++rpdos;
      EXPECT_EQ(f.dlc, 6);
    }
    if (fc == canopen::cob::kTpdo1) ++tpdo1;
    if (fc == canopen::cob::kTpdo2) ++tpdo2;
  }
  EXPECT_EQ(syncs, 1);
  EXPECT_EQ(rpdos, 4);
  EXPECT_EQ(tpdo1, 4);
  EXPECT_EQ(tpdo2, 4);
}

TEST(MotorBridgeCycle, MeasuredSpeedsFollowCommands) {
  Rig rig;
  rig.Command(kSpeeds);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  rig.RunUntil([](const MotorState&) { return false; }, 100);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(rig.last.velocity_rad_s[i], kSpeeds[i], 0.01 * std::fabs(kSpeeds[i])) << i;
    EXPECT_TRUE(ms::Usable(rig.last.status[i])) << rig.last.status[i];
    EXPECT_FALSE(rig.last.status[i] & ms::kCommandStale);
  }
  // Position integrates the speed: 100 ms at 100 rad/s is about 10 rad.
  EXPECT_GT(rig.last.position_rad[0], 8.0);
  EXPECT_LT(rig.last.position_rad[1], -8.0);
  // Disabled command: zero speed, drives stay enabled.
  rig.Command(kSpeeds, false);
  rig.RunUntil([](const MotorState&) { return false; }, 100);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(rig.last.velocity_rad_s[i], 0.0, 0.5);
    EXPECT_TRUE(rig.last.status[i] & ms::kOperationEnabled);
  }
}

// First tick whose RPDO to drive `node` carries target 0.
int64_t FirstZeroTargetUs(const std::vector<std::pair<int64_t, CanFrame>>& rpdos, uint8_t node) {
  for (const auto& [t, f] : rpdos) {
    if (f.id == canopen::cob::kRpdo1 + node &&
        canopen::SignExtend(canopen::GetLe(&f.data[2], 4), 32) == 0) {
      return t;
    }
  }
  return -1;
}

TEST(MotorBridgeWatchdog, TargetGoesToZeroWithinWatchdogPlusOneTick) {
  Rig rig;
  rig.Command(kSpeeds);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  rig.RunUntil([](const MotorState&) { return false; }, 50);
  const int64_t last_command_us = rig.now_us - rig.period_us();
  rig.command.reset();  // the drivetrain stops publishing
  std::vector<std::pair<int64_t, CanFrame>> rpdos;
  for (int k = 0; k < 30; ++k) {
    rig.bus.ClearLog();
    const int64_t t = rig.now_us;
    rig.last = rig.Step();
    for (const CanFrame& f : rig.bus.log()) {
      if (canopen::FunctionCode(f.id) == canopen::cob::kRpdo1) rpdos.push_back({t, f});
    }
  }
  for (int i = 0; i < 4; ++i) {
    const int64_t t0 = FirstZeroTargetUs(rpdos, rig.config.node_ids[i]);
    ASSERT_GE(t0, 0) << i;
    const int64_t after_us = t0 - last_command_us;
    EXPECT_GT(after_us, 20000 - rig.period_us()) << "watchdog fired early";
    EXPECT_LE(after_us, 20000 + rig.period_us()) << "watchdog late";
  }
  EXPECT_TRUE(rig.last.status[0] & ms::kCommandStale);
  EXPECT_TRUE(rig.last.status[0] & ms::kOperationEnabled);  // zero-velocity policy
}

TEST(MotorBridgeWatchdog, QuickStopPolicyRampsToZeroAndReEnablesOnFreshCommands) {
  MotorBridgeConfig c;
  c.watchdog_action = WatchdogAction::kQuickStop;
  Rig rig(c);
  rig.Command(kSpeeds);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  rig.RunUntil([](const MotorState&) { return false; }, 50);
  rig.command.reset();
  const double ms_to_qs = rig.RunUntil(
      [](const MotorState& s) {
        for (int i = 0; i < 4; ++i) {
          if (!(s.status[i] & ms::kQuickStop) || std::fabs(s.velocity_rad_s[i]) > 1.0) return false;
        }
        return true;
      },
      200);
  ASSERT_GE(ms_to_qs, 0);
  EXPECT_LE(ms_to_qs, 20 + 2 + 40);  // watchdog + tick + ramp and plant lag
  rig.Command(kSpeeds);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 100), 0);
}

TEST(MotorBridgeSupervision, DriveWhoseHeartbeatStopsIsReportedAndTheOthersHold) {
  Rig rig;
  rig.Command(kSpeeds);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  rig.RunUntil([](const MotorState&) { return false; }, 50);
  rig.emu.DropHeartbeat(2, true);
  const double ms_lost = rig.RunUntil(
      [](const MotorState& s) { return (s.status[2] & ms::kHeartbeatLost) != 0; }, 200);
  ASSERT_GE(ms_lost, 0);
  // Timeout 60 ms after the last heartbeat, which came at most 20 ms before the drop.
  EXPECT_LE(ms_lost, 60 + 2 + 2);
  EXPECT_GE(ms_lost, 60 - 20);
  EXPECT_FALSE(rig.bridge.status().drives[2].heartbeat_ok);
  rig.RunUntil([](const MotorState&) { return false; }, 100);
  for (int i : {0, 1, 3}) {
    EXPECT_TRUE(ms::Usable(rig.last.status[i])) << i;
    EXPECT_NEAR(rig.last.velocity_rad_s[i], kSpeeds[i], 1.0) << i;
  }
  EXPECT_FALSE(ms::Usable(rig.last.status[2]));
  // The lost drive still hears the bridge: it was told to quick-stop.
  EXPECT_EQ(rig.emu.drive(2).state(), cia402::State::kQuickStopActive);
  EXPECT_NEAR(rig.emu.plant().Read(2).velocity_rad_s, 0.0, 1.0);
  rig.emu.DropHeartbeat(2, false);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return ms::Usable(s.status[2]); }, 100), 0);
  EXPECT_EQ(rig.bridge.status().drives[2].heartbeat_losses, 1);
}

TEST(MotorBridgeSupervision, DriveFaultEmcyReachesStatusAndFaultResetRecovers) {
  Rig rig;
  rig.Command(kSpeeds);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  rig.emu.InjectFault(1, canopen::emcy::kOverCurrent);
  const MotorState s = rig.Step();
  EXPECT_TRUE(s.status[1] & ms::kEmcy);
  EXPECT_EQ(rig.bridge.status().drives[1].emcy_code, 0x2310);
  ASSERT_GE(rig.RunUntil([](const MotorState& st) { return (st.status[1] & ms::kFault) != 0; }, 20),
            0);
  ASSERT_GE(rig.RunUntil([&](const MotorState& st) { return rig.AllEnabled(st); }, 300), 0);
  EXPECT_EQ(rig.bridge.status().drives[1].fault_resets, 1);
  EXPECT_EQ(rig.bridge.status().drives[1].emcy_code, 0);  // error reset EMCY
  EXPECT_FALSE(rig.last.status[1] & ms::kEmcy);
}

TEST(MotorBridgeSupervision, SilentPeerEpisodeIsRecovered) {
  Rig rig;
  rig.Command(kSpeeds);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  rig.emu.GoSilent(rig.now_us, 300000);
  ASSERT_GE(rig.RunUntil(
                [](const MotorState& s) {
                  for (int i = 0; i < 4; ++i) {
                    if (!(s.status[i] & ms::kHeartbeatLost)) return false;
                  }
                  return true;
                },
                200),
            0);
  // Silent drives stop themselves: their consumer lost the bridge's heartbeat.
  rig.RunUntil([](const MotorState&) { return false; }, 150);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(rig.emu.drive(i).state(), cia402::State::kFault) << i;
    EXPECT_NEAR(rig.emu.plant().Read(i).velocity_rad_s, 0.0, 1.0) << i;
  }
  const double ms_back = rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 1000);
  ASSERT_GE(ms_back, 0);
  rig.RunUntil([](const MotorState&) { return false; }, 50);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(rig.last.velocity_rad_s[i], kSpeeds[i], 1.0) << i;
    EXPECT_EQ(rig.bridge.status().drives[i].fault_resets, 1) << i;
  }
}

TEST(MotorBridgeSupervision, DrivesStopWithin100msWhenTheBridgeDies) {
  Rig rig;
  const double ms_stop = rig.MsToStopAfterTheBridgeDies(kSpeeds, 50);
  ASSERT_GE(ms_stop, 0);
  EXPECT_LE(ms_stop, 100.0);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(rig.emu.drive(i).state(), cia402::State::kFault);
}

TEST(MotorBridgeSupervision, RebootedDriveIsSetUpAgain) {
  Rig rig;
  rig.Command(kSpeeds);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  rig.tool_end->Send(canopen::MakeNmt(canopen::NmtCommand::kResetNode, rig.config.node_ids[3]));
  rig.Step();
  EXPECT_FALSE(rig.Step().status[3] & ms::kOperationEnabled);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 300), 0);
  EXPECT_EQ(rig.bridge.status().drives[3].restarts, 1);
  EXPECT_EQ(rig.emu.drive(3).od().Get(cia402::kModesOfOperation, 0), 9u);
}

TEST(MotorBridgeBus, BusOffErrorFrameIsRecoveredAndCounted) {
  Rig rig;
  rig.Command(kSpeeds);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  rig.bridge_end->set_status({canopen::BusState::kBusOff, 256, 0});
  rig.bridge_end->set_restart_works(false);
  CanFrame err;
  err.error = true;
  err.id = 0x40;  // CAN_ERR_BUSOFF
  err.dlc = 8;
  rig.bridge_end->Inject(err);
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(rig.Step().status[0] & ms::kBusError);
  EXPECT_GE(rig.bridge_end->restarts(), 3);  // retried every tick while off
  EXPECT_EQ(rig.bridge.status().bus_off_count, 0);
  rig.bridge_end->set_restart_works(true);
  rig.RunUntil([](const MotorState&) { return false; }, 10);
  EXPECT_EQ(rig.bridge.status().bus_off_count, 1);
  EXPECT_EQ(rig.bridge.status().error_frames, 1);
  EXPECT_FALSE(rig.last.status[0] & ms::kBusError);
  EXPECT_TRUE(rig.AllEnabled(rig.last));
}

TEST(MotorBridgeBus, FullTransmitQueueIsCountedNotWaitedOn) {
  Rig rig;
  rig.Command(kSpeeds);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  rig.bridge_end->set_tx_full(true);
  for (int k = 0; k < 5; ++k) rig.Step();
  EXPECT_GE(rig.bridge.status().tx_dropped, 5 * 5);  // SYNC + 4 RPDO per tick
  rig.bridge_end->set_tx_full(false);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 100), 0);
}

TEST(MotorBridgeBus, NonFiniteCommandIsRejected) {
  Rig rig;
  MotorCommand c;
  c.velocity_rad_s = {1.0, NAN, 0.0, 0.0};
  EXPECT_FALSE(rig.bridge.OnCommand(c, 0));
  EXPECT_EQ(rig.bridge.commands_rejected(), 1);
  EXPECT_FALSE(rig.bridge.CommandFresh(0));
}

// The robot file's no-load speed bounds every target, in the bridge and in the drives
// (0x6080, written at set-up).
TEST(MotorBridgeGuards, TargetsAreClampedToTheMaxMotorSpeed) {
  Rig rig;
  const double max = rig.config.max_motor_speed_rad_s;
  ASSERT_NEAR(max, 12.0 / 0.0134, 1e-6);
  rig.Command({3 * max, -3 * max, max / 2, 0.0});
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  rig.Step();
  EXPECT_NEAR(rig.emu.drive(0).TargetRadS(), max, 1e-3);
  EXPECT_NEAR(rig.emu.drive(1).TargetRadS(), -max, 1e-3);
  EXPECT_NEAR(rig.emu.drive(2).TargetRadS(), max / 2, 1e-3);
  EXPECT_GT(rig.bridge.commands_clamped(), 0);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(rig.emu.drive(i).od().Get(cia402::kMaxMotorSpeed, 0),
              static_cast<uint32_t>(rig.config.units.VelocityToCounts(max)))
        << "drive " << i;
  }
}

TEST(MotorBridgeGuards, ConfigWithoutMaxMotorSpeedIsRefused) {
  canopen::MemoryBus bus;
  auto end = bus.Attach();
  EXPECT_THROW(MotorBridge(MotorBridgeConfig{}, *end), std::invalid_argument);
}

// A forged far-future utime or seq is refused and counted, and the real stream goes on:
// the bridge never waits for a time that does not come.
TEST(MotorBridgeGuards, CommandsFromTheFutureOrGoingBackwardsAreRejected) {
  Rig rig;
  rig.Command(kSpeeds);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  rig.command.reset();
  const MotorState tick = rig.Step();
  MotorCommand c;
  c.velocity_rad_s = kSpeeds;
  c.enable = true;
  c.utime = tick.utime;
  c.seq = tick.seq;
  EXPECT_TRUE(rig.bridge.OnCommand(c, rig.now_us));
  MotorCommand forged = c;
  forged.utime = tick.utime + 101000;  // 101 ms ahead of the newest tick
  EXPECT_FALSE(rig.bridge.OnCommand(forged, rig.now_us));
  forged = c;
  forged.utime = INT64_MAX / 2;
  EXPECT_FALSE(rig.bridge.OnCommand(forged, rig.now_us));
  forged = c;
  forged.seq = tick.seq + 1000000;
  EXPECT_FALSE(rig.bridge.OnCommand(forged, rig.now_us));
  EXPECT_EQ(rig.bridge.rejects().future, 3);
  forged = c;
  forged.utime = tick.utime - 2000;
  EXPECT_FALSE(rig.bridge.OnCommand(forged, rig.now_us));
  forged = c;
  forged.seq = tick.seq - 1;
  EXPECT_FALSE(rig.bridge.OnCommand(forged, rig.now_us));
  EXPECT_EQ(rig.bridge.rejects().backwards, 2);
  EXPECT_TRUE(rig.bridge.OnCommand(c, rig.now_us));  // a repeat of the newest is fine
  // The next real commands are taken as ever.
  for (int k = 0; k < 20; ++k) {
    const MotorState s = rig.Step();
    c.utime = s.utime;
    c.seq = s.seq;
    ASSERT_TRUE(rig.bridge.OnCommand(c, rig.now_us)) << "tick " << k;
  }
  EXPECT_TRUE(rig.AllEnabled(rig.Step()));
  EXPECT_EQ(rig.bridge.commands_rejected(), 5);
}

// 0x00000181 as a 29-bit id has the low bits of drive 1's TPDO1: it must not be read as one.
TEST(MotorBridgeGuards, ExtendedIdFramesNeverAliasADrivesObjects) {
  Rig rig;
  rig.Command(kSpeeds);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  for (uint32_t id : {0x181u, 0x701u, 0x081u}) {
    CanFrame f;
    f.id = id;
    f.extended = true;
    f.dlc = 8;
    f.data = {0x08, 0x00, 0x05, 0x00, 0x00, 0x00, 0x00, 0x00};  // statusword Fault; boot-up
    rig.tool_end->Send(f);
  }
  const MotorState s = rig.Step();
  EXPECT_TRUE(rig.AllEnabled(s));
  EXPECT_EQ(rig.bridge.status().drives[0].emcy_count, 0);
  EXPECT_EQ(rig.bridge.status().drives[0].restarts, 0);
  EXPECT_FALSE(s.status[0] & ms::kFault);
}

CanFrame EmcyFrom(uint8_t node, uint16_t code) {
  canopen::Emcy e;
  e.node = node;
  e.error_code = code;
  return canopen::MakeEmcy(e);
}

MotorBridgeConfig WithShippedEmcyPolicy() {
  MotorBridgeConfig c = LoadMotorBridgeConfig("config/motor_bridge.yaml");
  EXPECT_FALSE(c.emcy_policy.empty());
  return c;
}

// An EMCY the policy names quick_stop stops its drive (the others run on, the drivetrain
// then holds the robot) until the drive's error reset; a reported one only shows.
TEST(MotorBridgeEmcyPolicy, QuickStopCodeStopsTheDriveUntilItsErrorReset) {
  Rig rig(WithShippedEmcyPolicy());
  rig.Command(kSpeeds);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  rig.tool_end->Send(EmcyFrom(rig.config.node_ids[2], 0x4210));  // device temperature
  ASSERT_GE(
      rig.RunUntil([](const MotorState& s) { return (s.status[2] & ms::kQuickStop) != 0; }, 20), 0);
  EXPECT_TRUE(rig.bridge.status().drives[2].emcy_stop);
  EXPECT_TRUE(rig.last.status[2] & ms::kEmcy);
  EXPECT_FALSE(ms::Usable(rig.last.status[2]));
  EXPECT_TRUE(ms::Usable(rig.last.status[0]));
  rig.RunUntil([](const MotorState&) { return false; }, 200);
  EXPECT_EQ(rig.emu.drive(2).TargetRadS(), 0.0);
  EXPECT_FALSE(rig.AllEnabled(rig.last)) << "released without an error reset";
  rig.tool_end->Send(EmcyFrom(rig.config.node_ids[2], canopen::emcy::kNoError));
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 100), 0);
  EXPECT_FALSE(rig.bridge.status().drives[2].emcy_stop);
}

TEST(MotorBridgeEmcyPolicy, ReportedCodeLeavesTheDriveRunning) {
  Rig rig(WithShippedEmcyPolicy());
  rig.Command(kSpeeds);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  rig.tool_end->Send(EmcyFrom(rig.config.node_ids[1], 0x8120));  // CAN error passive
  rig.RunUntil([](const MotorState&) { return false; }, 100);
  EXPECT_TRUE(rig.AllEnabled(rig.last));
  EXPECT_TRUE(rig.last.status[1] & ms::kEmcy);
  EXPECT_EQ(rig.bridge.status().drives[1].emcy_code, 0x8120);
  EXPECT_FALSE(rig.bridge.status().drives[1].emcy_stop);
}

TEST(MotorBridgeEmcyPolicy, PatternsAndFirstMatchWin) {
  std::vector<EmcyRule> policy = {*ParseEmcyPattern("0x4210", EmcyAction::kReport),
                                  *ParseEmcyPattern("0x4xxx", EmcyAction::kQuickStop),
                                  *ParseEmcyPattern("81xX", EmcyAction::kReport)};
  EXPECT_EQ(EmcyActionFor(policy, 0x4210), EmcyAction::kReport);
  EXPECT_EQ(EmcyActionFor(policy, 0x4310), EmcyAction::kQuickStop);
  EXPECT_EQ(EmcyActionFor(policy, 0x8130), EmcyAction::kReport);
  EXPECT_EQ(EmcyActionFor(policy, 0x2310), EmcyAction::kQuickStop);  // no rule: quick stop
  EXPECT_FALSE(ParseEmcyPattern("0x42", EmcyAction::kReport));
  EXPECT_FALSE(ParseEmcyPattern("0x42g0", EmcyAction::kReport));
}

// Three fault resets a minute (config), then the drive stays faulted and says so.
TEST(MotorBridgeSupervision, FaultResetsAreLimitedPerMinuteThenTheDriveStaysFaulted) {
  Rig rig;
  ASSERT_EQ(rig.config.fault_resets_per_minute, 3);
  rig.Command(kSpeeds);
  ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0);
  for (int k = 0; k < 3; ++k) {
    rig.emu.InjectFault(3, canopen::emcy::kOverCurrent);
    ASSERT_GE(rig.RunUntil([](const MotorState& s) { return (s.status[3] & ms::kFault) != 0; }, 20),
              0);
    ASSERT_GE(rig.RunUntil([&](const MotorState& s) { return rig.AllEnabled(s); }, 500), 0)
        << "reset " << k + 1;
  }
  EXPECT_EQ(rig.bridge.status().drives[3].fault_resets, 3);
  rig.emu.InjectFault(3, canopen::emcy::kOverCurrent);
  rig.RunUntil([](const MotorState&) { return false; }, 2000);
  EXPECT_TRUE(rig.last.status[3] & ms::kFault);
  EXPECT_TRUE(rig.bridge.status().drives[3].fault_latched);
  EXPECT_EQ(rig.bridge.status().drives[3].fault_resets, 3);
  EXPECT_TRUE(ms::Usable(rig.last.status[0]));  // the others are not touched
}

TEST(MotorBridgeConfig, ReceivedIdsAreTheDrivesObjectsOnly) {
  MotorBridgeConfig c;
  const std::vector<uint32_t> ids = ReceivedIds(c);
  EXPECT_EQ(ids.size(), 20u);
  for (uint32_t want : {0x081u, 0x181u, 0x281u, 0x581u, 0x701u, 0x704u, 0x584u}) {
    EXPECT_NE(std::find(ids.begin(), ids.end(), want), ids.end()) << std::hex << want;
  }
  for (uint32_t other : {0x000u, 0x080u, 0x201u, 0x601u, 0x77Fu, 0x185u}) {
    EXPECT_EQ(std::find(ids.begin(), ids.end(), other), ids.end()) << std::hex << other;
  }
}

}  // namespace
}  // namespace occ::motor_bridge
