// Motor bridge configuration (config/motor_bridge.yaml), loaded and validated once.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "canopen/bus_load.h"
#include "canopen/drive_profile.h"

namespace occ::motor_bridge {

enum class WatchdogAction {
  kZeroVelocity,  // stay in Operation Enabled with target 0 (the drive's own ramp)
  kQuickStop,     // controlword Quick Stop: the drive ramps on 0x6085 and holds
};

// What an EMCY error code does to its drive.
enum class EmcyAction {
  kQuickStop,  // the drive is told to quick-stop until it sends the error reset (0x0000)
  kReport,     // counted and reported only
};

// One rule of the EMCY policy: a CiA 301 error code pattern, four hex digits where 'x'
// matches any digit ("0x2310", "0x4xxx").
struct EmcyRule {
  uint16_t code = 0;
  uint16_t mask = 0xFFFF;  // the digits that must match
  EmcyAction action = EmcyAction::kQuickStop;
  bool Matches(uint16_t c) const { return (c & mask) == code; }
};

// The first matching rule decides; a code no rule matches quick-stops its drive.
EmcyAction EmcyActionFor(const std::vector<EmcyRule>& policy, uint16_t code);
// "0x4xxx" -> rule; nullopt if it is not 4 hex digits or x (with an optional 0x).
std::optional<EmcyRule> ParseEmcyPattern(const std::string& pattern, EmcyAction action);

struct MotorBridgeConfig {
  std::string source_file;
  std::string interface = "can0";
  bool virtual_bus = false;  // vcan: skip bitrate/restart-ms/state calls
  uint32_t bitrate_bit_s = 1000000;
  uint32_t restart_ms = 0;  // 0: bus-off is recovered explicitly by can_do_restart
  double rate_hz = 500.0;   // SYNC / RPDO / TPDO cycle
  std::array<uint8_t, 4> node_ids{1, 2, 3, 4};  // FL, FR, RR, RL
  uint8_t bridge_node_id = 127;                 // heartbeat producer id of the bridge
  double watchdog_ms = 20.0;
  WatchdogAction watchdog_action = WatchdogAction::kZeroVelocity;
  double bridge_heartbeat_ms = 10.0;   // bridge producer period
  double drive_consumer_ms = 30.0;     // drives fault if the bridge is silent this long
  double drive_heartbeat_ms = 20.0;    // drives' producer period (0x1017)
  double heartbeat_timeout_ms = 60.0;  // bridge declares a drive lost after this
  double sdo_timeout_ms = 50.0;
  double boot_retry_ms = 500.0;              // re-send NMT reset to a drive that stays silent
  double quick_stop_decel_rad_s2 = 20000.0;  // written to 0x6085
  double max_bus_load_percent = 80.0;        // worst case; refuse above unless overridden
  double status_rate_hz = 10.0;
  // Set from the robot file (MaxMotorSpeed): targets are clamped to it and it is written to
  // each drive's max profile velocity (0x6080). MotorBridge refuses a config without it.
  double max_motor_speed_rad_s = 0.0;
  // A command whose utime lies further ahead of the newest tick is rejected (a forged or
  // corrupted time must not hold the bridge); seq: this many ticks' worth at rate_hz.
  double max_command_future_ms = 100.0;
  std::vector<EmcyRule> emcy_policy;
  // Fault resets per drive; once used up the drive stays faulted (latched) until it boots
  // again or the bridge restarts: a drive that keeps faulting needs a person.
  int fault_resets_per_minute = 3;
  canopen::DriveUnits units;
};

MotorBridgeConfig LoadMotorBridgeConfig(const std::string& path);
// Load, then max_motor_speed_rad_s from the robot file (MaxMotorSpeed).
MotorBridgeConfig LoadMotorBridgeConfig(const std::string& path, const std::string& robot_path);
MotorBridgeConfig ParseMotorBridgeConfig(const std::string& yaml, const std::string& origin);

// The 11-bit ids the bridge receives: per drive EMCY, TPDO1, TPDO2, SDO response and
// heartbeat (its CAN_RAW_FILTER).
std::vector<uint32_t> ReceivedIds(const MotorBridgeConfig& c);

// The cyclic frames the configuration puts on the bus, for the bus-load figure.
std::vector<canopen::CyclicFrame> CyclicFrames(const MotorBridgeConfig& c);

}  // namespace occ::motor_bridge
