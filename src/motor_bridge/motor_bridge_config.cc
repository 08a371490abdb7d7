#include "motor_bridge/motor_bridge_config.h"

#include <cctype>
#include <set>

#include "canopen/frame.h"
#include "common/config.h"
#include "common/robot_config.h"

namespace occ::motor_bridge {

EmcyAction EmcyActionFor(const std::vector<EmcyRule>& policy, uint16_t code) {
  for (const EmcyRule& r : policy) {
    if (r.Matches(code)) return r.action;
  }
  return EmcyAction::kQuickStop;
}

std::optional<EmcyRule> ParseEmcyPattern(const std::string& pattern, EmcyAction action) {
  std::string digits = pattern;
  if (digits.rfind("0x", 0) == 0 || digits.rfind("0X", 0) == 0) digits = digits.substr(2);
  if (digits.size() != 4) return std::nullopt;
  EmcyRule r;
  r.action = action;
  r.mask = 0;
  for (char ch : digits) {
    r.code = static_cast<uint16_t>(r.code << 4);
    r.mask = static_cast<uint16_t>(r.mask << 4);
    if (ch == 'x' || ch == 'X') continue;
    if (!std::isxdigit(static_cast<unsigned char>(ch))) return std::nullopt;
    r.code |= static_cast<uint16_t>(std::stoi(std::string(1, ch), nullptr, 16));
    r.mask |= 0xF;
  }
  return r;
}

namespace {

std::vector<EmcyRule> ParseEmcyPolicy(const ConfigReader& r) {
  std::vector<EmcyRule> policy;
  if (!r.Has("emcy_policy")) return policy;
  for (const ConfigReader& rule : r.Children("emcy_policy")) {
    const std::string code = rule.GetString("code");
    const std::string action = rule.GetEnum("action", {"quick_stop", "report"}, "quick_stop");
    const auto parsed =
        ParseEmcyPattern(code, action == "report" ? EmcyAction::kReport : EmcyAction::kQuickStop);
    if (!parsed) rule.Fail("code", "'" + code + "' is not four hex digits or x, e.g. 0x4xxx");
    policy.push_back(*parsed);
    rule.Finish();
  }
  return policy;
}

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
  c.max_command_future_ms =
      r.GetDouble("max_command_future_ms", c.max_command_future_ms, Range::Closed(1, 10000));
  c.emcy_policy = ParseEmcyPolicy(r);
  c.fault_resets_per_minute =
      static_cast<int>(r.GetInt("fault_resets_per_minute", c.fault_resets_per_minute, 0, 60));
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

MotorBridgeConfig LoadMotorBridgeConfig(const std::string& path, const std::string& robot_path) {
  MotorBridgeConfig c = LoadMotorBridgeConfig(path);
  c.max_motor_speed_rad_s = MaxMotorSpeed(LoadRobotConfig(robot_path));
  return c;
}

MotorBridgeConfig ParseMotorBridgeConfig(const std::string& yaml, const std::string& origin) {
  return Parse(ConfigReader::FromString(yaml, origin));
}

std::vector<uint32_t> ReceivedIds(const MotorBridgeConfig& c) {
  namespace cob = canopen::cob;
  std::vector<uint32_t> ids;
  for (uint8_t n : c.node_ids) {
    for (uint32_t code : {cob::kEmcy, cob::kTpdo1, cob::kTpdo2, cob::kSdoTx, cob::kHeartbeat}) {
      ids.push_back(code + n);
    }
  }
  return ids;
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
