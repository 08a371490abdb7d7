#include "motor_bridge/motor_bridge.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "canopen/codec.h"
#include "canopen/drive_profile.h"
#include "canopen/pdo.h"
#include "common/enum_names.h"
#include "common/motor_status.h"

namespace occ::motor_bridge {

namespace cia402 = canopen::cia402;
namespace cob = canopen::cob;
using canopen::CanFrame;
using canopen::NmtCommand;
using canopen::NmtState;

namespace {

// Error classes in the id of an error frame (linux/can/error.h).
constexpr uint32_t kCanErrBusOff = 0x00000040U;
constexpr uint32_t kCanErrRestarted = 0x00000100U;
// A drive that faults again right after a reset is not reset in a tight loop.
constexpr int64_t kFaultResetIntervalUs = 200000;
// fault_resets_per_minute counts the resets within this window.
constexpr int64_t kFaultResetWindowUs = 60000000;
// In the order of DrivePhase.
constexpr std::array<const char*, 5> kDrivePhaseNames = {"booting", "configuring", "starting",
                                                         "running", "lost"};

}  // namespace

const char* ToString(DrivePhase p) { return EnumName(p, kDrivePhaseNames, "?"); }

MotorBridge::MotorBridge(const MotorBridgeConfig& config, canopen::FrameTransport& bus)
    : config_(config),
      bus_(bus),
      producer_(config.bridge_node_id, static_cast<int64_t>(config.bridge_heartbeat_ms * 1000)) {
  if (!(config.max_motor_speed_rad_s > 0.0) || !std::isfinite(config.max_motor_speed_rad_s)) {
    throw std::invalid_argument(
        "motor bridge: max_motor_speed_rad_s must be set from the robot file (--robot), got " +
        std::to_string(config.max_motor_speed_rad_s));
  }
  for (int i = 0; i < 4; ++i) {
    drives_[i].node = config.node_ids[i];
    drives_[i].sdo =
        canopen::SdoClient(config.node_ids[i], static_cast<int64_t>(config.sdo_timeout_ms * 1000));
    drives_[i].heartbeat.set_timeout_us(static_cast<int64_t>(config.heartbeat_timeout_ms * 1000));
  }
  status_.bus_load = canopen::ComputeBusLoad(CyclicFrames(config), config.bitrate_bit_s);
}

int MotorBridge::IndexOf(uint8_t node) const {
  for (int i = 0; i < 4; ++i) {
    if (drives_[i].node == node) return i;
  }
  return -1;
}

void MotorBridge::Flush() {
  if (tx_.empty()) return;
  canopen::SendResult failure = canopen::SendResult::kOk;
  const size_t sent = bus_.SendMany(tx_, &failure);
  // The rest of a full queue is dropped, not retried: the loop never waits on the bus.
  const int64_t lost = static_cast<int64_t>(tx_.size() - sent);
  if (failure == canopen::SendResult::kQueueFull) status_.tx_dropped += lost;
  if (failure == canopen::SendResult::kError) status_.tx_errors += lost;
  tx_.clear();
}

void MotorBridge::Start(int64_t now_us) {
  for (Drive& d : drives_) SetPhase(d, DrivePhase::kBooting, now_us);
  Send(canopen::MakeNmt(NmtCommand::kResetCommunication, 0));
  next_status_us_ = now_us;
  Flush();
}

void MotorBridge::SetPhase(Drive& d, DrivePhase p, int64_t now_us) {
  d.phase = p;
  d.phase_since_us = now_us;
}

void MotorBridge::BeginConfigure(Drive& d, int64_t now_us) {
  const uint8_t n = d.node;
  canopen::SdoClient& s = d.sdo;
  s.Reset();
  s.Upload(cia402::kRatedCurrent, 0);
  s.Download(cia402::kModesOfOperation, 0, cia402::kModeCyclicSyncVelocity, 1);
  // PDO set-up order of CiA 301 §7.5.2.36: invalidate, clear count, map, set count,
  // transmission type 1 (every SYNC), validate.
  struct Pdo {
    uint16_t comm, map;
    uint32_t cob_id;
    canopen::PdoMapping mapping;
  };
  const Pdo pdos[] = {
      {canopen::kRpdoComm, canopen::kRpdoMap, cob::kRpdo1 + n, canopen::Rpdo1Mapping()},
      {canopen::kTpdoComm, canopen::kTpdoMap, cob::kTpdo1 + n, canopen::Tpdo1Mapping()},
      {canopen::kTpdoComm + 1, canopen::kTpdoMap + 1, cob::kTpdo2 + n, canopen::Tpdo2Mapping()},
  };
  for (const Pdo& p : pdos) {
    s.Download(p.comm, 1, canopen::kCobIdInvalid | p.cob_id, 4);
    s.Download(p.map, 0, 0, 1);
    for (size_t i = 0; i < p.mapping.entries.size(); ++i) {
      s.Download(p.map, static_cast<uint8_t>(i + 1), p.mapping.entries[i].Encoded(), 4);
    }
    s.Download(p.map, 0, static_cast<uint32_t>(p.mapping.entries.size()), 1);
    s.Download(p.comm, 2, 1, 1);
    s.Download(p.comm, 1, p.cob_id, 4);
  }
  s.Download(canopen::kCommCyclePeriod, 0,
             static_cast<uint32_t>(std::lround(1e6 / config_.rate_hz)), 4);
  s.Download(cia402::kQuickStopDeceleration, 0,
             static_cast<uint32_t>(config_.quick_stop_decel_rad_s2 /
                                   config_.units.velocity_rad_s_per_count),
             4);
  s.Download(cia402::kMaxMotorSpeed, 0,
             static_cast<uint32_t>(config_.units.VelocityToCounts(config_.max_motor_speed_rad_s)),
             4);
  s.Download(canopen::kProducerHeartbeat, 0, static_cast<uint32_t>(config_.drive_heartbeat_ms), 2);
  s.Download(canopen::kConsumerHeartbeat, 1,
             (static_cast<uint32_t>(config_.bridge_node_id) << 16) |
                 static_cast<uint32_t>(config_.drive_consumer_ms),
             4);
  d.controlword = 0;
  SetPhase(d, DrivePhase::kConfiguring, now_us);
  if (auto f = s.Poll(now_us)) Send(*f);
}

bool MotorBridge::OnCommand(const MotorCommand& cmd, int64_t now_us) {
  for (double v : cmd.velocity_rad_s) {
    if (!std::isfinite(v)) {
      ++rejects_.non_finite;
      return false;
    }
  }
  // The newest tick is the reference: a command answers a tick the bridge has published.
  const int64_t newest_us = seq_ > 0 ? tick_us_ : now_us;
  const int64_t future_us = std::llround(config_.max_command_future_ms * 1000);
  const int64_t future_ticks = std::llround(config_.max_command_future_ms * config_.rate_hz / 1000);
  if (cmd.utime > newest_us + future_us || cmd.seq > seq_ - 1 + future_ticks) {
    ++rejects_.future;
    return false;
  }
  if (has_command_ && (cmd.utime < command_.utime || cmd.seq < command_.seq)) {
    ++rejects_.backwards;
    return false;
  }
  command_ = cmd;
  bool clamped = false;
  const double max = config_.max_motor_speed_rad_s;
  for (double& v : command_.velocity_rad_s) {
    clamped = clamped || std::fabs(v) > max;
    v = std::clamp(v, -max, max);
  }
  if (clamped) ++commands_clamped_;
  command_us_ = now_us;
  has_command_ = true;
  return true;
}

bool MotorBridge::CommandFresh(int64_t now_us) const {
  return now_us - command_us_ <= static_cast<int64_t>(config_.watchdog_ms * 1000);
}

bool MotorBridge::AllBooted() const {
  for (const Drive& d : drives_) {
    if (d.phase != DrivePhase::kRunning) return false;
  }
  return true;
}

bool MotorBridge::AllRunning() const {
  for (const Drive& d : drives_) {
    if (d.phase != DrivePhase::kRunning ||
        cia402::DecodeStatusword(d.statusword) != cia402::State::kOperationEnabled) {
      return false;
    }
  }
  return true;
}

void MotorBridge::OnErrorFrame(const CanFrame& f) {
  ++status_.error_frames;
  if (f.id & kCanErrBusOff) {
    bus_off_ = true;
    if (config_.restart_ms == 0) bus_.RestartBus();
    next_status_us_ = 0;  // confirm the recovery on the next tick
  }
  if ((f.id & kCanErrRestarted) && bus_off_) {
    bus_off_ = false;
    ++status_.bus_off_count;
  }
}

void MotorBridge::OnHeartbeat(Drive& d, NmtState s, int64_t now_us) {
  d.heartbeat.OnHeartbeat(now_us, s);
  if (s == NmtState::kBootUp) {
    if (d.phase == DrivePhase::kStarting || d.phase == DrivePhase::kRunning ||
        d.phase == DrivePhase::kLost) {
      ++status_.drives[IndexOf(d.node)].restarts;
    }
    // A drive that boots has no error pending and its fault-reset budget starts over.
    d.emcy_stop = false;
    d.fault_latched = false;
    d.fault_resets_us.clear();
    BeginConfigure(d, now_us);
    return;
  }
  switch (d.phase) {
    case DrivePhase::kBooting:
      BeginConfigure(d, now_us);  // up already: set it up from where it is
      break;
    case DrivePhase::kStarting:
      if (s == NmtState::kOperational) SetPhase(d, DrivePhase::kRunning, now_us);
      break;
    case DrivePhase::kLost:
    case DrivePhase::kRunning:
      if (s == NmtState::kOperational) {
        SetPhase(d, DrivePhase::kRunning, now_us);
      } else {
        Send(canopen::MakeNmt(NmtCommand::kStart, d.node));
        SetPhase(d, DrivePhase::kStarting, now_us);
      }
      break;
    case DrivePhase::kConfiguring:
      break;
  }
}

void MotorBridge::OnEmcy(Drive& d, uint16_t code) {
  DriveReport& r = status_.drives[IndexOf(d.node)];
  ++r.emcy_count;
  r.emcy_code = code;
  // 0x0000 = error reset; 0x8140 = recovered from bus-off (information).
  d.emcy_active = code != canopen::emcy::kNoError && code != canopen::emcy::kCanBusOffRecovered;
  d.emcy_stop = d.emcy_active && EmcyActionFor(config_.emcy_policy, code) == EmcyAction::kQuickStop;
}

void MotorBridge::ProcessFrame(const CanFrame& f, int64_t now_us) {
  if (f.error) {
    OnErrorFrame(f);
    return;
  }
  // 29-bit frames are not CANopen: their low bits must not pass for a drive's objects.
  if (f.extended || f.rtr) return;
  const int i = IndexOf(canopen::NodeOf(f.id));
  if (i < 0) return;
  Drive& d = drives_[i];
  switch (canopen::FunctionCode(f.id)) {
    case cob::kHeartbeat:
      if (auto hb = canopen::ParseHeartbeat(f)) OnHeartbeat(d, hb->state, now_us);
      break;
    case cob::kEmcy:
      if (auto e = canopen::ParseEmcy(f)) OnEmcy(d, e->error_code);
      break;
    case cob::kSdoTx:
      d.sdo.OnFrame(f);
      if (d.phase == DrivePhase::kConfiguring) {
        if (auto next = d.sdo.Poll(now_us)) Send(*next);
      }
      break;
    case cob::kTpdo1:
      if (auto v = canopen::UnpackPdo(f, canopen::Tpdo1Mapping())) {
        d.statusword = static_cast<uint16_t>((*v)[0]);
        d.velocity_counts = canopen::SignExtend((*v)[1], 32);
        d.current_permille = static_cast<int16_t>(canopen::SignExtend((*v)[2], 16));
        d.fresh_tpdo = true;
        if (d.phase == DrivePhase::kStarting) SetPhase(d, DrivePhase::kRunning, now_us);
      }
      break;
    case cob::kTpdo2:
      if (auto v = canopen::UnpackPdo(f, canopen::Tpdo2Mapping())) {
        d.position_counts = canopen::SignExtend((*v)[0], 32);
        d.voltage_counts = static_cast<int16_t>(canopen::SignExtend((*v)[1], 16));
      }
      break;
    default:
      break;
  }
}

void MotorBridge::Supervise(Drive& d, int64_t now_us) {
  DriveReport& r = status_.drives[IndexOf(d.node)];
  const int64_t retry_us = static_cast<int64_t>(config_.boot_retry_ms * 1000);
  // Heartbeats are watched once the drive produces them (0x1017 is set during set-up).
  const bool watched = d.phase == DrivePhase::kStarting || d.phase == DrivePhase::kRunning;
  if (watched && d.heartbeat.Lost(now_us)) {
    ++r.heartbeat_losses;
    SetPhase(d, DrivePhase::kLost, now_us);
  }
  switch (d.phase) {
    case DrivePhase::kBooting:
      if (now_us - d.phase_since_us > retry_us) {
        Send(canopen::MakeNmt(NmtCommand::kResetCommunication, d.node));
        d.phase_since_us = now_us;
      }
      break;
    case DrivePhase::kConfiguring:
      if (auto f = d.sdo.Poll(now_us)) Send(*f);
      if (d.sdo.Failed()) {
        r.sdo_failure = d.sdo.failure();
        Send(canopen::MakeNmt(NmtCommand::kResetCommunication, d.node));
        SetPhase(d, DrivePhase::kBooting, now_us);
      } else if (!d.sdo.Busy()) {
        d.rated_current_ma = d.sdo.Uploaded(cia402::kRatedCurrent, 0).value_or(0);
        Send(canopen::MakeNmt(NmtCommand::kStart, d.node));
        SetPhase(d, DrivePhase::kStarting, now_us);
      }
      break;
    case DrivePhase::kStarting:
      if (now_us - d.phase_since_us > retry_us) {
        Send(canopen::MakeNmt(NmtCommand::kStart, d.node));
        d.phase_since_us = now_us;
      }
      break;
    case DrivePhase::kRunning:
    case DrivePhase::kLost:
      break;
  }
  r.phase = d.phase;
  r.statusword = d.statusword;
  r.emcy_stop = d.emcy_stop;
  r.fault_latched = d.fault_latched;
  r.heartbeat_ok = d.heartbeat.seen() && !d.heartbeat.Lost(now_us);
}

bool MotorBridge::MayResetFault(Drive& d, int64_t now_us) {
  if (d.fault_latched || now_us - d.last_fault_reset_us < kFaultResetIntervalUs) return false;
  std::vector<int64_t>& t = d.fault_resets_us;
  t.erase(std::remove_if(t.begin(), t.end(),
                         [&](int64_t at) { return now_us - at >= kFaultResetWindowUs; }),
          t.end());
  if (static_cast<int>(t.size()) >= config_.fault_resets_per_minute) {
    d.fault_latched = true;
    return false;
  }
  t.push_back(now_us);
  d.last_fault_reset_us = now_us;
  return true;
}

uint16_t MotorBridge::Controlword(Drive& d, cia402::State state, bool fresh, int64_t now_us) {
  const bool stop = d.emcy_stop || estop_engaged() ||
                    (!fresh && config_.watchdog_action == WatchdogAction::kQuickStop);
  if (stop &&
      (state == cia402::State::kOperationEnabled || state == cia402::State::kQuickStopActive)) {
    return cia402::cw::kQuickStop;
  }
  const uint16_t cw =
      cia402::NextControlword(state, !d.emcy_stop && !estop_engaged(), d.controlword);
  if (cw != cia402::cw::kFaultReset) return cw;
  if (!MayResetFault(d, now_us)) return cia402::cw::kDisableVoltage;
  ++status_.drives[IndexOf(d.node)].fault_resets;
  return cw;
}

void MotorBridge::SendRpdo(Drive& d, int index, int64_t now_us) {
  const cia402::State state = cia402::DecodeStatusword(d.statusword);
  const bool fresh = CommandFresh(now_us);
  const uint16_t cw = Controlword(d, state, fresh, now_us);
  const bool follow = state == cia402::State::kOperationEnabled &&
                      cw == cia402::cw::kEnableOperation && fresh && command_.enable &&
                      !estop_engaged();
  const int32_t target =
      follow ? config_.units.VelocityToCounts(command_.velocity_rad_s[index]) : 0;
  d.controlword = cw;
  Send(canopen::PackPdo(cob::kRpdo1 + d.node, canopen::Rpdo1Mapping(),
                        {cw, static_cast<uint32_t>(target)}));
}

void MotorBridge::SuperviseBus(int64_t now_us) {
  if (now_us < next_status_us_) return;
  next_status_us_ = now_us + static_cast<int64_t>(1e6 / config_.status_rate_hz);
  status_.bus = bus_.ReadStatus();
  if (status_.bus.state == canopen::BusState::kBusOff) {
    bus_off_ = true;
    if (config_.restart_ms == 0) bus_.RestartBus();
    next_status_us_ = now_us;  // look again next tick
  } else if (bus_off_ && status_.bus.state != canopen::BusState::kUnknown) {
    bus_off_ = false;
    ++status_.bus_off_count;
  }
}

void MotorBridge::ProcessReceived(int64_t now_us) {
  while (auto f = bus_.Receive()) ProcessFrame(*f, now_us);
  Flush();
}

MotorState MotorBridge::Tick(int64_t now_us) {
  ProcessReceived(now_us);
  for (Drive& d : drives_) Supervise(d, now_us);
  SuperviseBus(now_us);

  MotorState s;
  s.utime = now_us;
  s.seq = seq_++;
  tick_us_ = now_us;
  const bool fresh = CommandFresh(now_us);
  for (int i = 0; i < 4; ++i) {
    Drive& d = drives_[i];
    const canopen::DriveUnits& u = config_.units;
    s.position_rad[i] = u.PositionFromCounts(d.position_counts);
    s.velocity_rad_s[i] = u.VelocityFromCounts(d.velocity_counts);
    s.current_a[i] = d.current_permille * 1e-3 * d.rated_current_ma * 1e-3;
    s.voltage_v[i] = d.voltage_counts * u.voltage_v_per_count;
    const cia402::State st = cia402::DecodeStatusword(d.statusword);
    int32_t bits = 0;
    if (d.phase == DrivePhase::kRunning && st == cia402::State::kOperationEnabled) {
      bits |= motor_status::kOperationEnabled;
    }
    if (st == cia402::State::kFault || st == cia402::State::kFaultReactionActive) {
      bits |= motor_status::kFault;
    }
    if (d.phase == DrivePhase::kLost) bits |= motor_status::kHeartbeatLost;
    if (d.emcy_active) bits |= motor_status::kEmcy;
    if (d.statusword & cia402::sw::kWarning) bits |= motor_status::kWarning;
    if (st == cia402::State::kQuickStopActive) bits |= motor_status::kQuickStop;
    if (!fresh) bits |= motor_status::kCommandStale;
    if (d.phase != DrivePhase::kRunning && d.phase != DrivePhase::kLost) {
      bits |= motor_status::kNotReady;
    }
    if (!d.fresh_tpdo) bits |= motor_status::kNoData;
    if (bus_off_) bits |= motor_status::kBusError;
    if (estop_engaged()) bits |= motor_status::kEstop;
    s.status[i] = bits;
    d.fresh_tpdo = false;
  }

  if (auto hb = producer_.Poll(now_us, NmtState::kOperational)) Send(*hb);
  for (int i = 0; i < 4; ++i) {
    Drive& d = drives_[i];
    if (d.phase == DrivePhase::kRunning) {
      SendRpdo(d, i, now_us);
    } else if (d.phase == DrivePhase::kLost) {
      // Its heartbeat is gone, but it may still hear us: ask it to stop.
      d.controlword = cia402::cw::kQuickStop;
      Send(canopen::PackPdo(cob::kRpdo1 + d.node, canopen::Rpdo1Mapping(), {d.controlword, 0}));
    }
  }
  Send(canopen::MakeSync());
  Flush();
  return s;
}

void MotorBridge::Shutdown() {
  for (Drive& d : drives_) {
    if (d.phase != DrivePhase::kRunning) continue;
    d.controlword = cia402::cw::kQuickStop;
    Send(canopen::PackPdo(cob::kRpdo1 + d.node, canopen::Rpdo1Mapping(), {d.controlword, 0}));
  }
  Send(canopen::MakeSync());
  Flush();
}

}  // namespace occ::motor_bridge
