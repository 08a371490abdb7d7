// CiA 402 state machine transitions (drive and master side), heartbeat timing and the
// in-memory bus.
#include <gtest/gtest.h>

#include "canopen/cia402.h"
#include "canopen/heartbeat.h"
#include "canopen/memory_bus.h"

namespace occ::canopen {
namespace {

using cia402::DecodeStatusword;
using cia402::DriveStateMachine;
using cia402::State;
namespace cw = cia402::cw;

TEST(Statusword, DecodesEveryStateOfTable30) {
  EXPECT_EQ(DecodeStatusword(0x0000), State::kNotReadyToSwitchOn);
  EXPECT_EQ(DecodeStatusword(0x0250), State::kSwitchOnDisabled);
  EXPECT_EQ(DecodeStatusword(0x0231), State::kReadyToSwitchOn);
  EXPECT_EQ(DecodeStatusword(0x0233), State::kSwitchedOn);
  EXPECT_EQ(DecodeStatusword(0x0637), State::kOperationEnabled);
  EXPECT_EQ(DecodeStatusword(0x0217), State::kQuickStopActive);
  EXPECT_EQ(DecodeStatusword(0x021F), State::kFaultReactionActive);
  EXPECT_EQ(DecodeStatusword(0x0218), State::kFault);
  for (State s : {State::kSwitchOnDisabled, State::kReadyToSwitchOn, State::kSwitchedOn,
                  State::kOperationEnabled, State::kQuickStopActive, State::kFaultReactionActive,
                  State::kFault}) {
    EXPECT_EQ(DecodeStatusword(cia402::StateBits(s) | cia402::sw::kRemote), s) << ToString(s);
  }
}

TEST(DriveStateMachine, ShutdownSwitchOnEnableReachesOperationEnabled) {
  DriveStateMachine d;
  d.OnControlword(cw::kShutdown);
  EXPECT_EQ(d.state(), State::kNotReadyToSwitchOn);  // ignored before power-up
  d.PowerUp();
  EXPECT_EQ(d.state(), State::kSwitchOnDisabled);
  d.OnControlword(cw::kEnableOperation);  // not allowed from Switch On Disabled
  EXPECT_EQ(d.state(), State::kSwitchOnDisabled);
  d.OnControlword(cw::kShutdown);
  EXPECT_EQ(d.state(), State::kReadyToSwitchOn);
  d.OnControlword(cw::kSwitchOn);
  EXPECT_EQ(d.state(), State::kSwitchedOn);
  EXPECT_FALSE(d.FollowsTarget());
  d.OnControlword(cw::kEnableOperation);
  EXPECT_EQ(d.state(), State::kOperationEnabled);
  EXPECT_TRUE(d.FollowsTarget());
  d.OnControlword(cw::kSwitchOn);  // disable operation (5)
  EXPECT_EQ(d.state(), State::kSwitchedOn);
}

TEST(DriveStateMachine, QuickStopHoldsThenDisableVoltage) {
  DriveStateMachine d;
  d.PowerUp();
  d.OnControlword(cw::kShutdown);
  d.OnControlword(cw::kEnableOperation);
  ASSERT_EQ(d.state(), State::kOperationEnabled);
  d.OnControlword(cw::kQuickStop);
  EXPECT_EQ(d.state(), State::kQuickStopActive);
  EXPECT_TRUE(d.Stopping());
  EXPECT_TRUE(d.PowerEnabled());
  d.StopCompleted();  // quick stop option: stay in Quick Stop Active
  EXPECT_EQ(d.state(), State::kQuickStopActive);
  d.OnControlword(cw::kDisableVoltage);
  EXPECT_EQ(d.state(), State::kSwitchOnDisabled);
  EXPECT_FALSE(d.PowerEnabled());
}

TEST(DriveStateMachine, FaultNeedsResetEdgeAndReturnsToSwitchOnDisabled) {
  DriveStateMachine d;
  d.PowerUp();
  d.OnControlword(cw::kShutdown);
  d.OnControlword(cw::kEnableOperation);
  d.RaiseFault();
  EXPECT_EQ(d.state(), State::kFaultReactionActive);
  d.OnControlword(cw::kFaultReset);  // ignored while the reaction runs
  EXPECT_EQ(d.state(), State::kFaultReactionActive);
  d.StopCompleted();
  EXPECT_EQ(d.state(), State::kFault);
  d.OnControlword(cw::kFaultReset);  // bit 7 was already high: no edge
  EXPECT_EQ(d.state(), State::kFault);
  d.OnControlword(cw::kDisableVoltage);
  d.OnControlword(cw::kFaultReset);  // rising edge
  EXPECT_EQ(d.state(), State::kSwitchOnDisabled);
}

TEST(Master, NextControlwordDrivesFromFaultToOperationEnabled) {
  DriveStateMachine d;
  d.PowerUp();
  d.RaiseFault();
  d.StopCompleted();
  ASSERT_EQ(d.state(), State::kFault);
  uint16_t control = cw::kFaultReset;  // the master's last word had bit 7 set
  int steps = 0;
  while (d.state() != State::kOperationEnabled && steps < 10) {
    const uint16_t status = cia402::StateBits(d.state());
    control = cia402::NextControlword(DecodeStatusword(status), true, control);
    d.OnControlword(control);
    ++steps;
  }
  EXPECT_EQ(d.state(), State::kOperationEnabled);
  // 0x00 (clear bit 7), 0x80 (reset edge), 0x06, 0x07, 0x0F.
  EXPECT_EQ(steps, 5);
  EXPECT_EQ(cia402::NextControlword(State::kOperationEnabled, false, control), cw::kDisableVoltage);
}

TEST(Heartbeat, ProducerKeepsPeriodAndConsumerTimesOut) {
  HeartbeatProducer p(5, 20000);
  ASSERT_TRUE(p.Poll(0, NmtState::kOperational));
  EXPECT_FALSE(p.Poll(19999, NmtState::kOperational));
  const auto f = p.Poll(20000, NmtState::kOperational);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->id, 0x705u);
  HeartbeatConsumer c(50000);
  EXPECT_FALSE(c.Lost(1000000));  // never seen: not lost, just absent
  c.OnHeartbeat(0, NmtState::kOperational);
  EXPECT_FALSE(c.Lost(50000));
  EXPECT_TRUE(c.Lost(50001));
  c.OnHeartbeat(60000, NmtState::kPreOperational);
  EXPECT_FALSE(c.Lost(60000));
  EXPECT_EQ(c.state(), NmtState::kPreOperational);
}

TEST(MemoryBus, DeliversToOthersInOrderNeverToSender) {
  MemoryBus bus;
  auto a = bus.Attach();
  auto b = bus.Attach();
  auto c = bus.Attach();
  ASSERT_EQ(a->Send(MakeSync()), SendResult::kOk);
  ASSERT_EQ(a->Send(MakeHeartbeat(1, NmtState::kOperational)), SendResult::kOk);
  EXPECT_FALSE(a->Receive());
  for (MemoryEndpoint* e : {b.get(), c.get()}) {
    auto f1 = e->Receive();
    auto f2 = e->Receive();
    ASSERT_TRUE(f1 && f2);
    EXPECT_EQ(f1->id, 0x080u);
    EXPECT_EQ(f2->id, 0x701u);
  }
  a->set_tx_full(true);
  EXPECT_EQ(a->Send(MakeSync()), SendResult::kQueueFull);
  EXPECT_FALSE(b->Receive());
}

// The names go into logs and into the bridge's status message (drive state, bus state).
TEST(Names, EveryStateAndBusStateKeepsItsName) {
  EXPECT_STREQ(ToString(State::kNotReadyToSwitchOn), "not-ready-to-switch-on");
  EXPECT_STREQ(ToString(State::kSwitchOnDisabled), "switch-on-disabled");
  EXPECT_STREQ(ToString(State::kReadyToSwitchOn), "ready-to-switch-on");
  EXPECT_STREQ(ToString(State::kSwitchedOn), "switched-on");
  EXPECT_STREQ(ToString(State::kOperationEnabled), "operation-enabled");
  EXPECT_STREQ(ToString(State::kQuickStopActive), "quick-stop-active");
  EXPECT_STREQ(ToString(State::kFaultReactionActive), "fault-reaction-active");
  EXPECT_STREQ(ToString(State::kFault), "fault");
  EXPECT_STREQ(ToString(BusState::kErrorActive), "error-active");
  EXPECT_STREQ(ToString(BusState::kErrorWarning), "error-warning");
  EXPECT_STREQ(ToString(BusState::kErrorPassive), "error-passive");
  EXPECT_STREQ(ToString(BusState::kBusOff), "bus-off");
  EXPECT_STREQ(ToString(BusState::kStopped), "stopped");
  EXPECT_STREQ(ToString(BusState::kUnknown), "unknown");
}

TEST(Names, AValueOutsideTheEnumGetsTheFallback) {
  EXPECT_STREQ(ToString(static_cast<State>(8)), "?");
  EXPECT_STREQ(ToString(static_cast<State>(-1)), "?");
  EXPECT_STREQ(ToString(static_cast<BusState>(6)), "unknown");
}

}  // namespace
}  // namespace occ::canopen
