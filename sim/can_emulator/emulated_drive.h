// One emulated CiA 402 drive in cyclic synchronous velocity mode: NMT slave, SDO
// server on its object dictionary, SYNC-driven PDOs with the mapping the master
// writes, heartbeat producer and consumer (0x1016: it faults when the master falls
// silent), EMCY on faults, and the 402 state machine with a quick-stop ramp.
//
// Pure: frames and time go in, frames come out; the motor is read and commanded
// through Target()/Powered() and UpdateMotor() by the emulator that owns the plant.
#pragma once

#include <cstdint>
#include <vector>

#include "can_emulator/plant.h"
#include "canopen/cia402.h"
#include "canopen/codec.h"
#include "canopen/drive_profile.h"
#include "canopen/heartbeat.h"
#include "canopen/object_dictionary.h"

namespace occ::can_emulator {

struct DriveParams {
  uint8_t node = 1;
  canopen::DriveUnits units;
  uint32_t rated_current_ma = 1740;
  double quick_stop_decel_rad_s2 = 20000.0;  // default of 0x6085 (in velocity units)
  double stopped_below_rad_s = 5.0;  // a ramp counts as done below this speed (encoder noise)
};

class EmulatedDrive {
 public:
  explicit EmulatedDrive(const DriveParams& p);

  // Power-on: boot-up message, NMT pre-operational.
  void PowerOn(int64_t now_us, std::vector<canopen::CanFrame>* out);
  void OnFrame(const canopen::CanFrame& f, int64_t now_us, std::vector<canopen::CanFrame>* out);
  // Heartbeat production and consumption.
  void Poll(int64_t now_us, std::vector<canopen::CanFrame>* out);
  // Reads the motor into the actual-value objects and advances the quick-stop ramp.
  void UpdateMotor(const MotorReading& m, double dt_s);

  // What the drive's speed controller is told.
  double TargetRadS() const { return command_rad_s_; }
  bool Powered() const { return sm_.PowerEnabled(); }

  // Fault injection.
  void DropHeartbeat(bool drop) { drop_heartbeat_ = drop; }
  void InjectFault(uint16_t emcy_code, std::vector<canopen::CanFrame>* out);
  // After a silent (bus-off) episode: CiA 301 EMCY "recovered from bus-off".
  void RecoveredFromBusOff(std::vector<canopen::CanFrame>* out);

  uint8_t node() const { return p_.node; }
  canopen::cia402::State state() const { return sm_.state(); }
  canopen::NmtState nmt() const { return nmt_; }
  uint16_t Statusword() const;
  const canopen::ObjectDictionary& od() const { return od_; }
  int64_t syncs() const { return syncs_; }

 private:
  void BuildDictionary();
  void ResetCommunication(int64_t now_us, std::vector<canopen::CanFrame>* out);
  void OnSync(std::vector<canopen::CanFrame>* out);
  void OnRpdo(const canopen::CanFrame& f);
  void OnControlword(uint16_t cw, std::vector<canopen::CanFrame>* out);
  void SendEmcy(uint16_t code, std::vector<canopen::CanFrame>* out);
  canopen::PdoMapping MappingAt(uint16_t map_index) const;
  bool PdoEnabled(uint16_t comm_index) const;

  DriveParams p_;
  canopen::ObjectDictionary od_;
  canopen::cia402::DriveStateMachine sm_;
  canopen::NmtState nmt_ = canopen::NmtState::kBootUp;
  canopen::HeartbeatProducer producer_;
  canopen::HeartbeatConsumer consumer_;
  uint8_t consumed_node_ = 0;
  bool drop_heartbeat_ = false;
  bool consumer_fault_reported_ = false;
  uint8_t tpdo_sync_count_[2] = {0, 0};
  // Latched by the RPDO, applied at the next SYNC (cyclic synchronous mode).
  int32_t rpdo_target_counts_ = 0;
  double target_rad_s_ = 0.0;
  double command_rad_s_ = 0.0;  // target after the quick-stop ramp
  double velocity_rad_s_ = 0.0;
  uint16_t error_code_ = 0;
  int64_t syncs_ = 0;
};

}  // namespace occ::can_emulator
