// CiA 402 (IEC 61800-7-201) power drive state machine: statusword decoding and
// encoding, controlword commands, the drive-side machine and the master's next step
// towards a wanted state. Object indices of the profile used by OCC are here too.
#pragma once

#include <cstdint>

namespace occ::canopen::cia402 {

// Objects (CiA 402-2).
inline constexpr uint16_t kControlword = 0x6040;
inline constexpr uint16_t kStatusword = 0x6041;
inline constexpr uint16_t kQuickStopOptionCode = 0x605A;
inline constexpr uint16_t kFaultReactionOptionCode = 0x605E;
inline constexpr uint16_t kModesOfOperation = 0x6060;
inline constexpr uint16_t kModesOfOperationDisplay = 0x6061;
inline constexpr uint16_t kPositionActual = 0x6064;         // int32, increments
inline constexpr uint16_t kVelocityActual = 0x606C;         // int32, velocity units
inline constexpr uint16_t kRatedCurrent = 0x6075;           // uint32, mA
inline constexpr uint16_t kCurrentActual = 0x6078;          // int16, per mille of rated current
inline constexpr uint16_t kMaxMotorSpeed = 0x6080;          // uint32, velocity units (as 0x60FF)
inline constexpr uint16_t kQuickStopDeceleration = 0x6085;  // uint32, velocity units / s
inline constexpr uint16_t kTargetVelocity = 0x60FF;         // int32, velocity units
inline constexpr uint16_t kErrorCode = 0x603F;
// Manufacturer-specific: motor terminal voltage, int16 in mV (offered by OCC's drives).
inline constexpr uint16_t kMotorVoltage = 0x2010;
inline constexpr int8_t kModeCyclicSyncVelocity = 9;

// Names in ToString (cia402.cc), in this order.
enum class State {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};
const char* ToString(State s);

// Statusword bits (CiA 402-2 Table 30).
namespace sw {
inline constexpr uint16_t kReadyToSwitchOn = 1 << 0;
inline constexpr uint16_t kSwitchedOn = 1 << 1;
inline constexpr uint16_t kOperationEnabled = 1 << 2;
inline constexpr uint16_t kFault = 1 << 3;
inline constexpr uint16_t kVoltageEnabled = 1 << 4;
inline constexpr uint16_t kQuickStop = 1 << 5;  // 0 = quick stop active
inline constexpr uint16_t kSwitchOnDisabled = 1 << 6;
inline constexpr uint16_t kWarning = 1 << 7;
inline constexpr uint16_t kRemote = 1 << 9;
inline constexpr uint16_t kTargetReached = 1 << 10;
}  // namespace sw

// Controlword commands (CiA 402-2 Table 28); bit 7 = fault reset (on its rising edge).
namespace cw {
inline constexpr uint16_t kDisableVoltage = 0x0000;
inline constexpr uint16_t kQuickStop = 0x0002;
inline constexpr uint16_t kShutdown = 0x0006;
inline constexpr uint16_t kSwitchOn = 0x0007;
inline constexpr uint16_t kEnableOperation = 0x000F;
inline constexpr uint16_t kFaultReset = 0x0080;
}  // namespace cw

State DecodeStatusword(uint16_t statusword);
// The state bits of `s` plus "voltage enabled" where powered; other bits are the caller's.
uint16_t StateBits(State s);

enum class Command {
  kNone,
  kShutdown,
  kSwitchOn,  // also "disable operation" from Operation Enabled
  kEnableOperation,
  kDisableVoltage,
  kQuickStop,
  kFaultReset,
};
// `previous` is the last controlword received: fault reset acts on the 0 -> 1 edge of bit 7.
Command DecodeControlword(uint16_t controlword, uint16_t previous);

// The drive side. Time-dependent reactions (quick-stop ramp, fault reaction) end
// when the drive calls StopCompleted().
class DriveStateMachine {
 public:
  State state() const { return state_; }
  // Power-up and self-test done: Not Ready To Switch On -> Switch On Disabled (transition 1).
  void PowerUp();
  // Applies a received controlword (transitions 2..12, 15, 16).
  void OnControlword(uint16_t controlword);
  // An error: any state -> Fault Reaction Active (transition 13).
  void RaiseFault();
  // The motor has stopped: Fault Reaction Active -> Fault (14); Quick Stop Active holds.
  void StopCompleted();
  // True while the drive must hold the motor under control (torque on).
  bool PowerEnabled() const;
  // True while the drive follows the target velocity.
  bool FollowsTarget() const { return state_ == State::kOperationEnabled; }
  // True while the drive must ramp to zero on its quick-stop deceleration.
  bool Stopping() const {
    return state_ == State::kQuickStopActive || state_ == State::kFaultReactionActive;
  }

 private:
  State state_ = State::kNotReadyToSwitchOn;
  uint16_t last_controlword_ = 0;
};

// The master side: the controlword that moves a drive one step from `current` towards
// Operation Enabled (`enable`) or Switch On Disabled (!enable). A drive in Fault gets
// a fault reset pulse: 0x0080 after `previous` had bit 7 clear, else 0x0000.
uint16_t NextControlword(State current, bool enable, uint16_t previous);

}  // namespace occ::canopen::cia402
