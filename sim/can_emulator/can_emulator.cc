#include "can_emulator/can_emulator.h"

namespace occ::can_emulator {

CanEmulator::CanEmulator(canopen::FrameTransport& bus, std::unique_ptr<MotorPlant> plant,
                         const std::array<DriveParams, 4>& drives)
    : bus_(bus), plant_(std::move(plant)) {
  for (const DriveParams& p : drives) drives_.emplace_back(p);
}

void CanEmulator::PowerOn(int64_t now_us) {
  for (EmulatedDrive& d : drives_) d.PowerOn(now_us, &out_);
  Flush();
}

void CanEmulator::ProcessFrames(int64_t now_us) {
  const bool quiet = silent(now_us);
  while (auto f = bus_.Receive()) {
    if (quiet) continue;  // a bus-off node hears nothing
    ++stats_.received;
    for (EmulatedDrive& d : drives_) d.OnFrame(*f, now_us, &out_);
  }
  if (was_silent_ && !quiet) {
    for (EmulatedDrive& d : drives_) d.RecoveredFromBusOff(&out_);
  }
  was_silent_ = quiet;
  for (EmulatedDrive& d : drives_) d.Poll(now_us, &out_);
  if (quiet) {
    stats_.tx_dropped += static_cast<int64_t>(out_.size());
    out_.clear();
  }
  Flush();
}

void CanEmulator::StepPlant(double dt_s) {
  std::array<double, 4> target{};
  std::array<bool, 4> powered{};
  for (int i = 0; i < 4; ++i) {
    target[i] = drives_[i].TargetRadS();
    powered[i] = drives_[i].Powered();
  }
  plant_->Step(target, powered, dt_s);
  for (int i = 0; i < 4; ++i) drives_[i].UpdateMotor(plant_->Read(i), dt_s);
}

void CanEmulator::InjectFault(int drive, uint16_t emcy_code) {
  drives_[drive].InjectFault(emcy_code, &out_);
  Flush();
}

void CanEmulator::Flush() {
  if (out_.empty()) return;
  canopen::SendResult failure = canopen::SendResult::kOk;
  const size_t sent = bus_.SendMany(out_, &failure);
  stats_.sent += static_cast<int64_t>(sent);
  stats_.tx_dropped += static_cast<int64_t>(out_.size() - sent);
  out_.clear();
}

}  // namespace occ::can_emulator
