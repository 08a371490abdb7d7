#include "canopen/cia402.h"

#include <array>

#include "common/enum_names.h"

namespace occ::canopen::cia402 {
namespace {

// In the order of State.
constexpr std::array<const char*, 8> kStateNames = {
    "not-ready-to-switch-on", "switch-on-disabled", "ready-to-switch-on",    "switched-on",
    "operation-enabled",      "quick-stop-active",  "fault-reaction-active", "fault"};

}  // namespace

const char* ToString(State s) { return EnumName(s, kStateNames, "?"); }

State DecodeStatusword(uint16_t s) {
  // Masks and values of CiA 402-2 Table 30.
  if ((s & 0x4F) == 0x00) return State::kNotReadyToSwitchOn;
  if ((s & 0x4F) == 0x40) return State::kSwitchOnDisabled;
  if ((s & 0x6F) == 0x21) return State::kReadyToSwitchOn;
  if ((s & 0x6F) == 0x23) return State::kSwitchedOn;
  if ((s & 0x6F) == 0x27) return State::kOperationEnabled;
  if ((s & 0x6F) == 0x07) return State::kQuickStopActive;
  if ((s & 0x4F) == 0x0F) return State::kFaultReactionActive;
  if ((s & 0x4F) == 0x08) return State::kFault;
  return State::kNotReadyToSwitchOn;
}

uint16_t StateBits(State s) {
  switch (s) {
    case State::kNotReadyToSwitchOn:
      return 0x0000;
    case State::kSwitchOnDisabled:
      return 0x0040;
    case State::kReadyToSwitchOn:
      return 0x0021 | sw::kVoltageEnabled;
    case State::kSwitchedOn:
      return 0x0023 | sw::kVoltageEnabled;
    case State::kOperationEnabled:
      return 0x0027 | sw::kVoltageEnabled;
    case State::kQuickStopActive:
      return 0x0007 | sw::kVoltageEnabled;
    case State::kFaultReactionActive:
      return 0x000F | sw::kVoltageEnabled;
    case State::kFault:
      return 0x0008;
  }
  return 0;
}

Command DecodeControlword(uint16_t c, uint16_t previous) {
  if ((c & cw::kFaultReset) && !(previous & cw::kFaultReset)) return Command::kFaultReset;
  if ((c & 0x0002) == 0) return Command::kDisableVoltage;
  if ((c & 0x0006) == 0x0002) return Command::kQuickStop;
  if ((c & 0x0007) == 0x0006) return Command::kShutdown;
  if ((c & 0x000F) == 0x0007) return Command::kSwitchOn;
  if ((c & 0x000F) == 0x000F) return Command::kEnableOperation;
  return Command::kNone;
}

void DriveStateMachine::PowerUp() {
  if (state_ == State::kNotReadyToSwitchOn) state_ = State::kSwitchOnDisabled;
}

void DriveStateMachine::OnControlword(uint16_t c) {
  const Command cmd = DecodeControlword(c, last_controlword_);
  last_controlword_ = c;
  switch (state_) {
    case State::kSwitchOnDisabled:
      if (cmd == Command::kShutdown) state_ = State::kReadyToSwitchOn;  // 2
      break;
    case State::kReadyToSwitchOn:
      if (cmd == Command::kSwitchOn) state_ = State::kSwitchedOn;               // 3
      if (cmd == Command::kEnableOperation) state_ = State::kOperationEnabled;  // 3 + 4
      if (cmd == Command::kDisableVoltage || cmd == Command::kQuickStop) {
        state_ = State::kSwitchOnDisabled;  // 7
      }
      break;
    case State::kSwitchedOn:
      if (cmd == Command::kEnableOperation) state_ = State::kOperationEnabled;  // 4
      if (cmd == Command::kShutdown) state_ = State::kReadyToSwitchOn;          // 6
      if (cmd == Command::kDisableVoltage || cmd == Command::kQuickStop) {
        state_ = State::kSwitchOnDisabled;  // 10
      }
      break;
    case State::kOperationEnabled:
      if (cmd == Command::kSwitchOn) state_ = State::kSwitchedOn;              // 5
      if (cmd == Command::kShutdown) state_ = State::kReadyToSwitchOn;         // 8
      if (cmd == Command::kDisableVoltage) state_ = State::kSwitchOnDisabled;  // 9
      if (cmd == Command::kQuickStop) state_ = State::kQuickStopActive;        // 11
      break;
    case State::kQuickStopActive:
      if (cmd == Command::kDisableVoltage) state_ = State::kSwitchOnDisabled;   // 12
      if (cmd == Command::kEnableOperation) state_ = State::kOperationEnabled;  // 16
      break;
    case State::kFault:
      if (cmd == Command::kFaultReset) state_ = State::kSwitchOnDisabled;  // 15
      break;
    case State::kNotReadyToSwitchOn:
    case State::kFaultReactionActive:
      break;
  }
}

void DriveStateMachine::RaiseFault() {
  if (state_ != State::kFault) state_ = State::kFaultReactionActive;
}

void DriveStateMachine::StopCompleted() {
  if (state_ == State::kFaultReactionActive) state_ = State::kFault;
}

bool DriveStateMachine::PowerEnabled() const {
  return state_ == State::kOperationEnabled || state_ == State::kQuickStopActive ||
         state_ == State::kFaultReactionActive;
}

uint16_t NextControlword(State current, bool enable, uint16_t previous) {
  switch (current) {
    case State::kFault:
      return (previous & cw::kFaultReset) ? cw::kDisableVoltage : cw::kFaultReset;
    case State::kNotReadyToSwitchOn:
    case State::kFaultReactionActive:
      return cw::kDisableVoltage;
    case State::kSwitchOnDisabled:
      return enable ? cw::kShutdown : cw::kDisableVoltage;
    case State::kReadyToSwitchOn:
      return enable ? cw::kSwitchOn : cw::kDisableVoltage;
    case State::kSwitchedOn:
    case State::kOperationEnabled:
      return enable ? cw::kEnableOperation : cw::kDisableVoltage;
    case State::kQuickStopActive:
      return cw::kDisableVoltage;
  }
  return cw::kDisableVoltage;
}

}  // namespace occ::canopen::cia402
