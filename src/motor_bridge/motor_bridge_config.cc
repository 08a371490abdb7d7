#include "motor_bridge/motor_bridge_config.h"

#include <set>

#include "common/config.h"

namespace occ::motor_bridge {

namespace {

MotorBridgeConfig Parse(const ConfigReader& r) {
  MotorBridgeConfig c;
  c.source_file = r.file();
  c.interface = r.GetString("interface", c.interface);
  c.virtual_bus = r.GetBool("virtual_bus", c.virtual_bus);
  c.bitrate_bit_s =
      static_cast<uint32_t>(r.GetInt("bitrate_bit_s", c.bitrate_bit_s, 10000, 1000000));
  c.restart_ms = static_cast<uint32_t>(r.GetInt("restart_ms", c.restart_ms, 0, 60000));
  c.rate_hz = r.GetDouble("rate_hz", c.rate_hz, Range::Closed(10.0, 2000.0));
  const std::vector<double> ids = r.GetDoubles("node_ids", 4, {1, 2, 3, 4}, Range::Closed(1, 127));
  std::set<int> seen;
  for (int i = 0; i < 4; ++i) {
    c.node_ids[i] = static_cast<uint8_t>(ids[i]);
    if (ids[i] != c.node_ids[i] || !seen.insert(c.node_ids[i]).second) {
      r.Fail("node_ids", "must be four distinct integers in 1..127");
    }
  }
  c.bridge_node_id = static_cast<uint8_t>(r.GetInt("bridge_node_id", c.bridge_node_id, 1, 127));
  if (seen.count(c.bridge_node_id)) r.Fail("bridge_node_id", "must differ from the drives' ids");
  c.watchdog_ms = r.GetDouble("watchdog_ms", c.watchdog_ms, Range::Closed(1.0, 1000.0));
  const std::string action =
      r.GetEnum("watchdog_action", {"zero_velocity", "quick_stop"}, "zero_velocity");
  c.watchdog_action =
      action == "quick_stop" ? WatchdogAction::kQuickStop : WatchdogAction::kZeroVelocity;
  if (r.HasChild("heartbeat")) {
    ConfigReader hb = r.Child("heartbeat");
    c.bridge_heartbeat_ms =
        hb.GetDouble("bridge_period_ms", c.bridge_heartbeat_ms, Range::Closed(1, 1000));
    c.drive_consumer_ms =
        hb.GetDouble("drive_consumer_ms", c.drive_consumer_ms, Range::Closed(1, 65535));
    c.drive_heartbeat_ms =
        hb.GetDouble("drive_period_ms", c.drive_heartbeat_ms, Range::Closed(1, 65535));
    c.heartbeat_timeout_ms =
        hb.GetDouble("bridge_timeout_ms", c.heartbeat_timeout_ms, Range::Closed(1, 65535));
    hb.Finish();
  }
  if (c.drive_consumer_ms <= c.bridge_heartbeat_ms) {
    r.Fail("heartbeat.drive_consumer_ms", "must exceed heartbeat.bridge_period_ms");
  }
  if (c.heartbeat_timeout_ms <= c.drive_heartbeat_ms) {
    r.Fail("heartbeat.bridge_timeout_ms", "must exceed heartbeat.drive_period_ms");
  }
  c.sdo_timeout_ms = r.GetDouble("sdo_timeout_ms", c.sdo_timeout_ms, Range::Closed(1, 10000));
  c.boot_retry_ms = r.GetDouble("boot_retry_ms", c.boot_retry_ms, Range::Closed(10, 60000));
  c.quick_stop_decel_rad_s2 =
      r.GetDouble("quick_stop_decel_rad_s2", c.quick_stop_decel_rad_s2, Range::Positive());
  c.max_bus_load_percent =
      r.GetDouble("max_bus_load_percent", c.max_bus_load_percent, Range::Closed(1, 100));
  c.status_rate_hz = r.GetDouble("status_rate_hz", c.status_rate_hz, Range::Closed(0.1, 100));
  if (r.HasChild("units")) {
    ConfigReader u = r.Child("units");
    c.units.velocity_rad_s_per_count = u.GetDouble(
        "velocity_rad_s_per_count", c.units.velocity_rad_s_per_count, Range::Positive());
    c.units.position_counts_per_rev =
        u.GetDouble("position_counts_per_rev", c.units.position_counts_per_rev, Range::Positive());
    c.units.voltage_v_per_count =
        u.GetDouble("voltage_v_per_count", c.units.voltage_v_per_count, Range::Positive());
    u.Finish();
  }
  r.Finish();
  return c;
}

}  // namespace

MotorBridgeConfig LoadMotorBridgeConfig(const std::string& path) {
  return Parse(ConfigReader::FromFile(path));
}

MotorBridgeConfig ParseMotorBridgeConfig(const std::string& yaml, const std::string& origin) {
  return Parse(ConfigReader::FromString(yaml, origin));
}

std::vector<canopen::CyclicFrame> CyclicFrames(const MotorBridgeConfig& c) {
  const double r = c.rate_hz;
  return {
      {"SYNC", 0, r},
      {"RPDO1 x4 (cw, target)", canopen::Rpdo1Mapping().Bytes(), 4 * r},
      {"TPDO1 x4 (sw, vel, cur)", canopen::Tpdo1Mapping().Bytes(), 4 * r},
      {"TPDO2 x4 (pos, volt)", canopen::Tpdo2Mapping().Bytes(), 4 * r},
      {"heartbeat bridge", 1, 1000.0 / c.bridge_heartbeat_ms},
      {"heartbeat drives x4", 1, 4 * 1000.0 / c.drive_heartbeat_ms},
  };
}

}  // namespace occ::motor_bridge
