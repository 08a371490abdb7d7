// Four emulated CiA 402 drives on one frame transport, their motors on a MotorPlant.
//
//   CAN frames in --> EmulatedDrive x4 --> target speeds --> MotorPlant.Step(dt)
//   CAN frames out <-- TPDO/heartbeat/EMCY <-- motor readings <--'
//
// Fault injection: drop a drive's heartbeat, raise a drive fault (EMCY), go silent
// (the peer side of a bus-off: nothing sent or received for a while, then the drives
// report "recovered from bus-off" by EMCY and carry on).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "can_emulator/emulated_drive.h"
#include "can_emulator/plant.h"
#include "canopen/transport.h"

namespace occ::can_emulator {

struct EmulatorStats {
  int64_t received = 0;
  int64_t sent = 0;
  int64_t tx_dropped = 0;  // transport refused (queue full) or silent
};

class CanEmulator {
 public:
  CanEmulator(canopen::FrameTransport& bus, std::unique_ptr<MotorPlant> plant,
              const std::array<DriveParams, 4>& drives);

  // Boot-up of all four drives.
  void PowerOn(int64_t now_us);
  // Handles every waiting frame (call as soon as the transport is readable, so TPDOs
  // answer SYNC promptly), then the drives' timers.
  void ProcessFrames(int64_t now_us);
  // Advances the plant by dt_s and feeds the readings back to the drives.
  void StepPlant(double dt_s);

  void DropHeartbeat(int drive, bool drop) { drives_[drive].DropHeartbeat(drop); }
  void InjectFault(int drive, uint16_t emcy_code);
  // Silent until `until_us` (now + duration).
  void GoSilent(int64_t now_us, int64_t duration_us) { silent_until_us_ = now_us + duration_us; }
  bool silent(int64_t now_us) const { return now_us < silent_until_us_; }

  const EmulatedDrive& drive(int i) const { return drives_[i]; }
  const MotorPlant& plant() const { return *plant_; }
  const EmulatorStats& stats() const { return stats_; }

 private:
  void Flush();

  canopen::FrameTransport& bus_;
  std::unique_ptr<MotorPlant> plant_;
  std::vector<EmulatedDrive> drives_;
  std::vector<canopen::CanFrame> out_;
  int64_t silent_until_us_ = 0;
  bool was_silent_ = false;
  EmulatorStats stats_;
};

}  // namespace occ::can_emulator
