#include "can_emulator/emulated_drive.h"

#include <algorithm>
#include <cmath>

#include "canopen/pdo.h"

namespace occ::can_emulator {

using canopen::Access;
using canopen::CanFrame;
using canopen::NmtState;
namespace cob = canopen::cob;
namespace cia402 = canopen::cia402;
namespace sdo_abort = canopen::sdo_abort;

EmulatedDrive::EmulatedDrive(const DriveParams& p) : p_(p), producer_(p.node, 0), consumer_(0) {
  BuildDictionary();
}

void EmulatedDrive::BuildDictionary() {
  od_ = canopen::ObjectDictionary();
  const uint8_t n = p_.node;
  od_.Add(0x1000, 0, 4, 0x00020192, Access::kReadOnly);  // CiA 402 drive
  od_.Add(0x1001, 0, 1, 0, Access::kReadOnly);           // error register
  od_.Add(canopen::kCommCyclePeriod, 0, 4, 0);
  od_.Add(canopen::kConsumerHeartbeat, 0, 1, 1, Access::kReadOnly);
  od_.Add(canopen::kConsumerHeartbeat, 1, 4, 0);
  od_.Add(canopen::kProducerHeartbeat, 0, 2, 0);
  od_.Add(0x1018, 0, 1, 1, Access::kReadOnly);
  od_.Add(0x1018, 1, 4, 0x4F4343, Access::kReadOnly);  // vendor id "OCC"
  const uint32_t rpdo_cob[2] = {cob::kRpdo1 + n, canopen::kCobIdInvalid | (cob::kRpdo2 + n)};
  const uint32_t tpdo_cob[2] = {cob::kTpdo1 + n, cob::kTpdo2 + n};
  for (uint16_t i = 0; i < 2; ++i) {
    od_.Add(canopen::kRpdoComm + i, 0, 1, 2, Access::kReadOnly);
    od_.Add(canopen::kRpdoComm + i, 1, 4, rpdo_cob[i]);
    od_.Add(canopen::kRpdoComm + i, 2, 1, 0xFF);
    od_.Add(canopen::kTpdoComm + i, 0, 1, 2, Access::kReadOnly);
    od_.Add(canopen::kTpdoComm + i, 1, 4, tpdo_cob[i]);
    od_.Add(canopen::kTpdoComm + i, 2, 1, 0xFF);
    for (uint16_t map : {static_cast<uint16_t>(canopen::kRpdoMap + i),
                         static_cast<uint16_t>(canopen::kTpdoMap + i)}) {
      // Mapping entries may only change while the count (sub 0) is zero (CiA 301).
      for (uint8_t s = 1; s <= 8; ++s) {
        od_.Add(map, s, 4, 0, Access::kReadWrite, [this, map](uint32_t v) -> uint32_t {
          if (od_.Get(map, 0) != 0) return sdo_abort::kWrongState;
          const canopen::PdoEntry e = canopen::PdoEntry::Decode(v);
          const auto size = od_.SizeOf(e.index, e.subindex);
          if (!size || *size * 8 != e.bits) return 0x06040041;  // object cannot be mapped
          return 0;
        });
      }
      od_.Add(map, 0, 1, 0, Access::kReadWrite, [this, map](uint32_t v) -> uint32_t {
        if (v > 8) return sdo_abort::kValueRange;
        canopen::PdoMapping m;
        for (uint8_t s = 1; s <= v; ++s)
          m.entries.push_back(canopen::PdoEntry::Decode(od_.Get(map, s)));
        return m.Valid() ? 0 : 0x06040042;  // mapped objects exceed the PDO length
      });
    }
  }
  od_.Add(cia402::kMotorVoltage, 0, 2, 0, Access::kReadOnly);
  od_.Add(cia402::kErrorCode, 0, 2, 0, Access::kReadOnly);
  od_.Add(cia402::kControlword, 0, 2, 0);
  od_.Add(cia402::kStatusword, 0, 2, 0, Access::kReadOnly);
  od_.Add(cia402::kQuickStopOptionCode, 0, 2, 6);      // ramp on quick-stop deceleration, stay
  od_.Add(cia402::kFaultReactionOptionCode, 0, 2, 2);  // ramp on quick-stop deceleration
  od_.Add(cia402::kModesOfOperation, 0, 1, 0, Access::kReadWrite, [](uint32_t v) -> uint32_t {
    return (v == 0 || v == static_cast<uint32_t>(cia402::kModeCyclicSyncVelocity))
               ? 0
               : sdo_abort::kValueRange;
  });
  od_.Add(cia402::kModesOfOperationDisplay, 0, 1, 0, Access::kReadOnly);
  od_.Add(cia402::kPositionActual, 0, 4, 0, Access::kReadOnly);
  od_.Add(cia402::kVelocityActual, 0, 4, 0, Access::kReadOnly);
  od_.Add(cia402::kRatedCurrent, 0, 4, p_.rated_current_ma, Access::kReadOnly);
  od_.Add(cia402::kCurrentActual, 0, 2, 0, Access::kReadOnly);
  od_.Add(cia402::kQuickStopDeceleration, 0, 4,
          static_cast<uint32_t>(p_.quick_stop_decel_rad_s2 / p_.units.velocity_rad_s_per_count));
  od_.Add(cia402::kTargetVelocity, 0, 4, 0);
  // Max motor speed, in the velocity units of 0x60FF: targets beyond it are clamped.
  od_.Add(cia402::kMaxMotorSpeed, 0, 4, 0x7FFFFFFF);
  od_.on_write = [this](uint16_t index, uint8_t sub) {
    if (index == canopen::kProducerHeartbeat) {
      producer_.set_period_us(1000 * static_cast<int64_t>(od_.Get(index, 0)));
    } else if (index == canopen::kConsumerHeartbeat && sub == 1) {
      const uint32_t v = od_.Get(index, 1);
      consumed_node_ = static_cast<uint8_t>((v >> 16) & 0x7F);
      consumer_.set_timeout_us(1000 * static_cast<int64_t>(v & 0xFFFF));
      consumer_.Reset();  // monitoring starts with the first heartbeat received
    } else if (index == cia402::kModesOfOperation) {
      od_.Set(cia402::kModesOfOperationDisplay, 0, od_.Get(index, 0));
    }
  };
}

void EmulatedDrive::PowerOn(int64_t now_us, std::vector<CanFrame>* out) {
  sm_.PowerUp();
  ResetCommunication(now_us, out);
}

void EmulatedDrive::ResetCommunication(int64_t now_us, std::vector<CanFrame>* out) {
  // Communication objects back to their defaults; application objects kept.
  const uint32_t mode = od_.Get(cia402::kModesOfOperation, 0);
  const uint32_t error = od_.Get(cia402::kErrorCode, 0);
  BuildDictionary();
  od_.Set(cia402::kModesOfOperation, 0, mode);
  od_.Set(cia402::kModesOfOperationDisplay, 0, mode);
  od_.Set(cia402::kErrorCode, 0, error);
  producer_ = canopen::HeartbeatProducer(p_.node, 0);
  consumer_ = canopen::HeartbeatConsumer(0);
  consumed_node_ = 0;
  consumer_fault_reported_ = false;
  tpdo_sync_count_[0] = tpdo_sync_count_[1] = 0;
  nmt_ = NmtState::kPreOperational;
  out->push_back(canopen::MakeHeartbeat(p_.node, NmtState::kBootUp));
  (void)now_us;
}

uint16_t EmulatedDrive::Statusword() const {
  uint16_t s = cia402::StateBits(sm_.state()) | cia402::sw::kRemote;
  if (sm_.FollowsTarget() && std::fabs(velocity_rad_s_ - target_rad_s_) < p_.stopped_below_rad_s) {
    s |= cia402::sw::kTargetReached;
  }
  return s;
}

void EmulatedDrive::OnFrame(const CanFrame& f, int64_t now_us, std::vector<CanFrame>* out) {
  if (f.error || f.extended) return;  // CANopen uses 11-bit ids only
  if (auto nmt = canopen::ParseNmt(f)) {
    if (nmt->node != 0 && nmt->node != p_.node) return;
    switch (nmt->command) {
      case canopen::NmtCommand::kStart:
        nmt_ = NmtState::kOperational;
        break;
      case canopen::NmtCommand::kStop:
        nmt_ = NmtState::kStopped;
        break;
      case canopen::NmtCommand::kEnterPreOperational:
        nmt_ = NmtState::kPreOperational;
        break;
      case canopen::NmtCommand::kResetNode:
        sm_ = cia402::DriveStateMachine();
        sm_.PowerUp();
        od_.Set(cia402::kErrorCode, 0, 0);
        ResetCommunication(now_us, out);
        break;
      case canopen::NmtCommand::kResetCommunication:
        ResetCommunication(now_us, out);
        break;
    }
    return;
  }
  if (canopen::IsSync(f)) {
    OnSync(out);
    return;
  }
  if (auto hb = canopen::ParseHeartbeat(f)) {
    if (consumed_node_ != 0 && hb->node == consumed_node_) consumer_.OnHeartbeat(now_us, hb->state);
    return;
  }
  if (f.id == cob::kSdoRx + p_.node) {
    if (nmt_ == NmtState::kStopped) return;
    const uint32_t cw_before = od_.Get(cia402::kControlword, 0);
    if (auto reply = canopen::ServeSdo(od_, p_.node, f)) out->push_back(*reply);
    const uint32_t cw_after = od_.Get(cia402::kControlword, 0);
    if (cw_after != cw_before) OnControlword(static_cast<uint16_t>(cw_after), out);
    return;
  }
  if (nmt_ == NmtState::kOperational && !f.rtr) {
    for (uint16_t i = 0; i < 2; ++i) {
      const uint32_t cob_id = od_.Get(canopen::kRpdoComm + i, 1);
      if (!(cob_id & canopen::kCobIdInvalid) && f.id == (cob_id & 0x7FF)) {
        const canopen::PdoMapping m = MappingAt(canopen::kRpdoMap + i);
        if (canopen::UnpackPdoIntoDictionary(f, m, od_)) {
          for (const canopen::PdoEntry& e : m.entries) {
            if (e.index == cia402::kControlword) {
              OnControlword(static_cast<uint16_t>(od_.Get(cia402::kControlword, 0)), out);
            }
          }
        }
      }
    }
  }
}

void EmulatedDrive::OnControlword(uint16_t cw, std::vector<CanFrame>* out) {
  const cia402::State before = sm_.state();
  sm_.OnControlword(cw);
  if (before == cia402::State::kFault && sm_.state() == cia402::State::kSwitchOnDisabled) {
    od_.Set(cia402::kErrorCode, 0, 0);
    od_.Set(0x1001, 0, 0);
    SendEmcy(canopen::emcy::kNoError, out);  // error reset
  }
}

canopen::PdoMapping EmulatedDrive::MappingAt(uint16_t map_index) const {
  canopen::PdoMapping m;
  const uint32_t n = od_.Get(map_index, 0);
  for (uint8_t s = 1; s <= n; ++s)
    m.entries.push_back(canopen::PdoEntry::Decode(od_.Get(map_index, s)));
  return m;
}

void EmulatedDrive::OnSync(std::vector<CanFrame>* out) {
  ++syncs_;
  if (nmt_ != NmtState::kOperational) return;
  // Cyclic synchronous velocity: the target received before SYNC takes effect now.
  const double max_rad_s = p_.units.VelocityFromCounts(
      static_cast<int32_t>(std::min<uint32_t>(od_.Get(cia402::kMaxMotorSpeed, 0), 0x7FFFFFFF)));
  target_rad_s_ = std::clamp(
      p_.units.VelocityFromCounts(static_cast<int32_t>(od_.Get(cia402::kTargetVelocity, 0))),
      -max_rad_s, max_rad_s);
  const bool csv = od_.Get(cia402::kModesOfOperation, 0) ==
                   static_cast<uint32_t>(cia402::kModeCyclicSyncVelocity);
  if (sm_.FollowsTarget()) command_rad_s_ = csv ? target_rad_s_ : 0.0;
  od_.Set(cia402::kStatusword, 0, Statusword());
  for (uint16_t i = 0; i < 2; ++i) {
    const uint32_t cob_id = od_.Get(canopen::kTpdoComm + i, 1);
    const uint32_t type = od_.Get(canopen::kTpdoComm + i, 2);
    if ((cob_id & canopen::kCobIdInvalid) || type < 1 || type > 240) continue;
    if (++tpdo_sync_count_[i] < type) continue;
    tpdo_sync_count_[i] = 0;
    const canopen::PdoMapping m = MappingAt(canopen::kTpdoMap + i);
    if (m.entries.empty()) continue;
    out->push_back(canopen::PackPdoFromDictionary(cob_id & 0x7FF, m, od_));
  }
}

void EmulatedDrive::Poll(int64_t now_us, std::vector<CanFrame>* out) {
  if (!drop_heartbeat_) {
    if (auto hb = producer_.Poll(now_us, nmt_)) out->push_back(*hb);
  }
  if (consumer_.Lost(now_us) && !consumer_fault_reported_) {
    consumer_fault_reported_ = true;
    consumer_.Reset();  // re-armed by the master's next heartbeat
    InjectFault(canopen::emcy::kHeartbeatError, out);
  }
  if (consumer_.seen()) consumer_fault_reported_ = false;
}

void EmulatedDrive::InjectFault(uint16_t emcy_code, std::vector<CanFrame>* out) {
  sm_.RaiseFault();
  od_.Set(cia402::kErrorCode, 0, emcy_code);
  od_.Set(0x1001, 0, 0x01 | (emcy_code >= 0x8100 && emcy_code < 0x8200 ? 0x10 : 0));
  SendEmcy(emcy_code, out);
}

void EmulatedDrive::RecoveredFromBusOff(std::vector<CanFrame>* out) {
  SendEmcy(canopen::emcy::kCanBusOffRecovered, out);
}

void EmulatedDrive::SendEmcy(uint16_t code, std::vector<CanFrame>* out) {
  canopen::Emcy e;
  e.node = p_.node;
  e.error_code = code;
  e.error_register = static_cast<uint8_t>(od_.Get(0x1001, 0));
  out->push_back(canopen::MakeEmcy(e));
}

void EmulatedDrive::UpdateMotor(const MotorReading& m, double dt_s) {
  velocity_rad_s_ = m.velocity_rad_s;
  const canopen::DriveUnits& u = p_.units;
  od_.Set(cia402::kVelocityActual, 0, static_cast<uint32_t>(u.VelocityToCounts(m.velocity_rad_s)));
  od_.Set(cia402::kPositionActual, 0, static_cast<uint32_t>(u.PositionToCounts(m.position_rad)));
  const double permille = std::round(1000.0 * m.current_a / (p_.rated_current_ma * 1e-3));
  od_.Set(
      cia402::kCurrentActual, 0,
      static_cast<uint16_t>(static_cast<int16_t>(std::fmax(-32767, std::fmin(32767, permille)))));
  const double mv = std::round(m.voltage_v / u.voltage_v_per_count);
  od_.Set(cia402::kMotorVoltage, 0,
          static_cast<uint16_t>(static_cast<int16_t>(std::fmax(-32767, std::fmin(32767, mv)))));
  const bool csv = od_.Get(cia402::kModesOfOperation, 0) ==
                   static_cast<uint32_t>(cia402::kModeCyclicSyncVelocity);
  if (sm_.FollowsTarget()) {
    command_rad_s_ = csv ? target_rad_s_ : 0.0;
  } else if (sm_.Stopping()) {
    const double decel = od_.Get(cia402::kQuickStopDeceleration, 0) * u.velocity_rad_s_per_count;
    const double step = decel * dt_s;
    command_rad_s_ = std::fabs(command_rad_s_) <= step
                         ? 0.0
                         : command_rad_s_ - std::copysign(step, command_rad_s_);
    if (command_rad_s_ == 0.0 && std::fabs(m.velocity_rad_s) < p_.stopped_below_rad_s) {
      sm_.StopCompleted();
    }
  } else {
    command_rad_s_ = 0.0;
  }
  if (!sm_.FollowsTarget()) target_rad_s_ = 0.0;
  od_.Set(cia402::kStatusword, 0, Statusword());
}

}  // namespace occ::can_emulator
