// Motor bridge configuration (config/motor_bridge.yaml), loaded and validated once.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "canopen/bus_load.h"
#include "canopen/drive_profile.h"

namespace occ::motor_bridge {

enum class WatchdogAction {
  kZeroVelocity,  // stay in Operation Enabled with target 0 (the drive's own ramp)
  kQuickStop,     // controlword Quick Stop: the drive ramps on 0x6085 and holds
};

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
  canopen::DriveUnits units;
};

MotorBridgeConfig LoadMotorBridgeConfig(const std::string& path);
MotorBridgeConfig ParseMotorBridgeConfig(const std::string& yaml, const std::string& origin);

// The cyclic frames the configuration puts on the bus, for the bus-load figure.
std::vector<canopen::CyclicFrame> CyclicFrames(const MotorBridgeConfig& c);

}  // namespace occ::motor_bridge
