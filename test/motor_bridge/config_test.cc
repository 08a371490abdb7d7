// config/motor_bridge.yaml loads; bad values are refused naming file and key; the
// bus-load figure of the configured frames.
#include "common/config.h"

#include <gtest/gtest.h>

#include "canopen/bus_load.h"
#include "motor_bridge/motor_bridge.h"
#include "motor_bridge/motor_bridge_config.h"

namespace occ::motor_bridge {
namespace {

TEST(MotorBridgeConfig, ShippedFileLoads) {
  const MotorBridgeConfig c = LoadMotorBridgeConfig("config/motor_bridge.yaml");
  EXPECT_EQ(c.rate_hz, 500.0);
  EXPECT_EQ(c.watchdog_ms, 20.0);
  EXPECT_EQ(c.node_ids[3], 4);
}

void ExpectRejected(const std::string& yaml, const std::string& key) {
  try {
    ParseMotorBridgeConfig(yaml, "test.yaml");
    FAIL() << "accepted: " << yaml;
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("test.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find(key), std::string::npos) << what;
  }
}

TEST(MotorBridgeConfig, BadValuesAreRejectedWithKey) {
  ExpectRejected("rate_hz: 0\n", "rate_hz");
  ExpectRejected("node_ids: [1, 2, 2, 4]\n", "node_ids");
  ExpectRejected("node_ids: [1, 2, 3, 200]\n", "node_ids");
  ExpectRejected("bridge_node_id: 2\n", "bridge_node_id");
  ExpectRejected("watchdog_action: brake\n", "watchdog_action");
  ExpectRejected("heartbeat: {bridge_period_ms: 50, drive_consumer_ms: 40}\n",
                 "heartbeat.drive_consumer_ms");
  ExpectRejected("wachdog_ms: 20\n", "wachdog_ms");
}

TEST(BusLoad, FourDrivesAt500HzAnd1kHz) {
  // Per cycle: SYNC (0 B, 47/55 bit), 4 RPDO (6 B, 95/115), 4 TPDO1 (8 B, 111/135),
  // 4 TPDO2 (6 B, 95/115); heartbeats 100/s from the bridge, 4 x 50/s from the drives
  // (1 B, 55/65). At 500 Hz: 642000 bit/s nominal, 777000 worst of 1 Mbit/s.
  MotorBridgeConfig c;
  canopen::BusLoad l = canopen::ComputeBusLoad(CyclicFrames(c), c.bitrate_bit_s);
  EXPECT_NEAR(l.nominal_percent, 64.2, 1e-9);
  EXPECT_NEAR(l.worst_percent, 77.7, 1e-9);
  c.rate_hz = 1000.0;
  l = canopen::ComputeBusLoad(CyclicFrames(c), c.bitrate_bit_s);
  EXPECT_NEAR(l.nominal_percent, 126.75, 1e-9);
  EXPECT_NEAR(l.worst_percent, 153.45, 1e-9);
}

// The names go into the bridge's status message (drive_phase).
TEST(DrivePhase, EveryPhaseKeepsItsName) {
  EXPECT_STREQ(ToString(DrivePhase::kBooting), "booting");
  EXPECT_STREQ(ToString(DrivePhase::kConfiguring), "configuring");
  EXPECT_STREQ(ToString(DrivePhase::kStarting), "starting");
  EXPECT_STREQ(ToString(DrivePhase::kRunning), "running");
  EXPECT_STREQ(ToString(DrivePhase::kLost), "lost");
  EXPECT_STREQ(ToString(static_cast<DrivePhase>(5)), "?");
}

}  // namespace
}  // namespace occ::motor_bridge
