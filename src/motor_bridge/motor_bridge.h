// The motor bridge's logic as a pure step over a frame transport: four CiA 402 drives
// in cyclic synchronous velocity mode. No clock, no LCM: times are passed in.
//
//   Start():  NMT reset communication -> per drive: boot-up -> SDO set-up (mode 9,
//             PDO mapping, SYNC period, heartbeats both ways, quick-stop deceleration,
//             rated current read back) -> NMT start -> 402 machine to Operation Enabled.
//   Tick():   received TPDOs/heartbeats/EMCY/error frames -> one MotorState; then one
//             RPDO per drive (controlword, target velocity) and SYNC.
//   OnCommand(): latest target speeds; older than watchdog_ms -> target 0 (or quick stop).
//
// Supervision per drive: heartbeat lost -> reported, told to quick-stop, the others hold;
// reappearing -> restarted (boot-up: full set-up); Fault -> fault reset (rate-limited)
// and back to Operation Enabled; EMCY -> status. Bus: error frames counted, bus-off
// recovered with RestartBus(), full transmit queue counted, never waited on.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "canopen/bus_load.h"
#include "canopen/cia402.h"
#include "canopen/heartbeat.h"
#include "canopen/sdo_client.h"
#include "canopen/transport.h"
#include "common/estop.h"
#include "common/stage_types.h"
#include "motor_bridge/motor_bridge_config.h"

namespace occ::motor_bridge {

struct MotorState {
  int64_t utime = 0;
  int64_t seq = 0;
  std::array<double, 4> position_rad{};
  std::array<double, 4> velocity_rad_s{};
  std::array<double, 4> current_a{};
  std::array<double, 4> voltage_v{};
  std::array<int32_t, 4> status{};  // common/motor_status.h
};

// Names in ToString (motor_bridge.cc), in this order.
enum class DrivePhase { kBooting, kConfiguring, kStarting, kRunning, kLost };
const char* ToString(DrivePhase p);

struct DriveReport {
  DrivePhase phase = DrivePhase::kBooting;
  uint16_t statusword = 0;
  bool heartbeat_ok = false;
  uint16_t emcy_code = 0;  // last EMCY error code, 0 after an error reset
  int64_t emcy_count = 0;
  int64_t fault_resets = 0;
  int64_t heartbeat_losses = 0;
  int64_t restarts = 0;  // unexpected boot-ups (after set-up had finished)
  std::string sdo_failure;
  bool emcy_stop = false;      // quick-stopped by the EMCY policy until the error reset
  bool fault_latched = false;  // fault resets used up: stays faulted (see config)
};

// Commands refused by OnCommand, by reason.
struct CommandRejects {
  int64_t non_finite = 0;
  int64_t backwards = 0;  // utime or seq older than the newest accepted command's
  int64_t future = 0;     // utime or seq ahead of the newest tick by more than allowed
  int64_t total() const { return non_finite + backwards + future; }
};

struct CanStatus {
  canopen::BusStatus bus;
  int64_t error_frames = 0;
  int64_t bus_off_count = 0;  // bus-off episodes recovered
  int64_t tx_dropped = 0;     // transmit queue full
  int64_t tx_errors = 0;      // other send failures
  canopen::BusLoad bus_load;
  std::array<DriveReport, 4> drives;
};

class MotorBridge {
 public:
  MotorBridge(const MotorBridgeConfig& config, canopen::FrameTransport& bus);

  void Start(int64_t now_us);
  MotorState Tick(int64_t now_us);
  // Handles every waiting frame now (SDO answers, heartbeats) without a tick; call when
  // the transport is readable so that the set-up does not wait a cycle per SDO.
  void ProcessReceived(int64_t now_us);
  // Returns false (and ignores it, counted in rejects()) for a command with non-finite
  // speeds, or whose utime or seq go backwards or lie more than max_command_future_ms
  // ahead of the newest tick (before the first tick: of `now_us`). Speeds beyond
  // max_motor_speed_rad_s are clamped to it (counted in commands_clamped()).
  bool OnCommand(const MotorCommand& cmd, int64_t now_us);
  // An operator's e-stop (estop_t, common/estop.h): `engaged` quick-stops every drive from
  // the next tick and latches until each source that engaged it has released it. Returns
  // false for a refused release.
  bool OnEstop(const std::string& source, bool engaged) { return estop_.On(source, engaged); }
  bool estop_engaged() const { return estop_.engaged(); }
  const Estop& estop() const { return estop_; }
  Estop& estop() { return estop_; }
  // Orderly stop: quick stop to every running drive.
  void Shutdown();

  const CanStatus& status() const { return status_; }
  bool AllRunning() const;
  // Every drive booted and configured (whatever its CiA 402 state): the bridge's readiness
  // while an e-stop holds the drives out of Operation Enabled.
  bool AllBooted() const;
  int64_t commands_rejected() const { return rejects_.total(); }
  const CommandRejects& rejects() const { return rejects_; }
  int64_t commands_clamped() const { return commands_clamped_; }
  bool CommandFresh(int64_t now_us) const;
  int64_t last_command_us() const { return command_us_; }

 private:
  struct Drive {
    uint8_t node = 0;
    DrivePhase phase = DrivePhase::kBooting;
    int64_t phase_since_us = 0;
    canopen::SdoClient sdo{0, 0};
    canopen::HeartbeatConsumer heartbeat;
    uint16_t statusword = 0;
    uint16_t controlword = 0;
    int32_t velocity_counts = 0;
    int32_t position_counts = 0;
    int16_t current_permille = 0;
    int16_t voltage_counts = 0;
    uint32_t rated_current_ma = 0;
    bool fresh_tpdo = false;
    bool emcy_active = false;
    bool emcy_stop = false;                // EMCY policy: quick stop until the error reset
    std::vector<int64_t> fault_resets_us;  // within the last minute
    bool fault_latched = false;
    int64_t last_fault_reset_us = INT64_MIN / 2;
  };

  void ProcessFrame(const canopen::CanFrame& f, int64_t now_us);
  void OnEmcy(Drive& d, uint16_t code);
  bool MayResetFault(Drive& d, int64_t now_us);
  uint16_t Controlword(Drive& d, canopen::cia402::State state, bool fresh, int64_t now_us);
  void OnHeartbeat(Drive& d, canopen::NmtState s, int64_t now_us);
  void OnErrorFrame(const canopen::CanFrame& f);
  void Supervise(Drive& d, int64_t now_us);
  void BeginConfigure(Drive& d, int64_t now_us);
  void SetPhase(Drive& d, DrivePhase p, int64_t now_us);
  void SendRpdo(Drive& d, int index, int64_t now_us);
  void SuperviseBus(int64_t now_us);
  // Frames are queued and sent in one batch at the end of each entry point.
  void Send(const canopen::CanFrame& f) { tx_.push_back(f); }
  void Flush();
  int IndexOf(uint8_t node) const;

  MotorBridgeConfig config_;
  canopen::FrameTransport& bus_;
  std::array<Drive, 4> drives_;
  canopen::HeartbeatProducer producer_;
  MotorCommand command_;
  int64_t command_us_ = INT64_MIN / 2;  // arrival of the newest accepted command
  bool has_command_ = false;
  CommandRejects rejects_;
  int64_t commands_clamped_ = 0;
  int64_t seq_ = 0;                  // of the next tick
  int64_t tick_us_ = INT64_MIN / 2;  // utime of the newest tick
  Estop estop_;
  int64_t next_status_us_ = 0;
  bool bus_off_ = false;
  CanStatus status_;
  std::vector<canopen::CanFrame> tx_;
};

}  // namespace occ::motor_bridge
