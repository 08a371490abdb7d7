// Bits of occ::motor_state_t.status[i], set by the motor bridge per drive and tick
// (the simulator sets kOperationEnabled only). A motor's data is usable when
// kOperationEnabled is set and none of kFault, kHeartbeatLost, kNoData is: Usable() below is
// the one rule, used by the drivetrain and the calibration alike. kNotReady never comes with
// kOperationEnabled, and missing data is kNoData, so neither needs a test of its own.
#pragma once

#include <cstdint>
#include <string>

namespace occ::motor_status {

inline constexpr int32_t kOperationEnabled = 1 << 0;  // CiA 402 state Operation Enabled
inline constexpr int32_t kFault = 1 << 1;             // Fault or Fault Reaction Active
inline constexpr int32_t kHeartbeatLost = 1 << 2;     // no drive heartbeat within its timeout
inline constexpr int32_t kEmcy = 1 << 3;              // an EMCY error is pending (not reset)
inline constexpr int32_t kWarning = 1 << 4;           // statusword warning bit
inline constexpr int32_t kQuickStop = 1 << 5;         // Quick Stop Active
inline constexpr int32_t kCommandStale = 1 << 6;      // watchdog: no fresh command, holding
inline constexpr int32_t kNotReady = 1 << 7;          // boot/configuration not finished
inline constexpr int32_t kNoData = 1 << 8;            // no process data since the last tick
inline constexpr int32_t kBusError = 1 << 9;          // bridge's CAN controller off/passive
inline constexpr int32_t kEstop = 1 << 10;            // an operator's e-stop holds the drive

inline bool Usable(int32_t s) {
  return (s & kOperationEnabled) && !(s & (kFault | kHeartbeatLost | kNoData));
}

// Why Usable(s) is false, for log lines: "fault, no data", ...; "" if it is true.
inline std::string UnusableReasons(int32_t s) {
  std::string why;
  const auto add = [&why](const char* reason) {
    why += (why.empty() ? "" : ", ") + std::string(reason);
  };
  if (!(s & kOperationEnabled)) add("not Operation Enabled");
  if (s & kFault) add("fault");
  if (s & kHeartbeatLost) add("heartbeat lost");
  if (s & kNoData) add("no data");
  return why;
}

}  // namespace occ::motor_status
