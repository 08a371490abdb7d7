// The PDO layout and units OCC's drives use, shared by the bridge (which writes the
// mapping by SDO at boot) and the drive emulator (which validates and applies it).
//
//   RPDO1 0x200+n  controlword 0x6040 (16) | target velocity 0x60FF (32)         6 bytes
//   TPDO1 0x180+n  statusword 0x6041 (16)  | velocity 0x606C (32) | current 0x6078 (16)  8 bytes
//   TPDO2 0x280+n  position 0x6064 (32)    | motor voltage 0x2010 (16)           6 bytes
//
// All three are synchronous (transmission type 1: every SYNC). Position needs its own
// frame: statusword + velocity + position + current is 96 bits, more than one frame.
#pragma once

#include <cmath>
#include <cstdint>

#include "canopen/cia402.h"
#include "canopen/pdo.h"

namespace occ::canopen {

// Velocity and position units on the wire.
struct DriveUnits {
  double velocity_rad_s_per_count = 0.001;  // 0x606C / 0x60FF: 1 count = 1 mrad/s
  double position_counts_per_rev = 2048.0;  // 0x6064: encoder increments per motor turn
  double voltage_v_per_count = 0.001;       // 0x2010: mV

  int32_t VelocityToCounts(double rad_s) const {
    const double c = std::round(rad_s / velocity_rad_s_per_count);
    return static_cast<int32_t>(std::fmax(-2147483647.0, std::fmin(2147483647.0, c)));
  }
  double VelocityFromCounts(int32_t c) const { return c * velocity_rad_s_per_count; }
  double PositionFromCounts(int32_t c) const { return c * 2.0 * M_PI / position_counts_per_rev; }
  int32_t PositionToCounts(double rad) const {
    return static_cast<int32_t>(std::llround(rad * position_counts_per_rev / (2.0 * M_PI)));
  }
};

inline PdoMapping Rpdo1Mapping() {
  return {{{cia402::kControlword, 0, 16}, {cia402::kTargetVelocity, 0, 32}}};
}
inline PdoMapping Tpdo1Mapping() {
  return {{{cia402::kStatusword, 0, 16},
           {cia402::kVelocityActual, 0, 32},
           {cia402::kCurrentActual, 0, 16}}};
}
inline PdoMapping Tpdo2Mapping() {
  return {{{cia402::kPositionActual, 0, 32}, {cia402::kMotorVoltage, 0, 16}}};
}

// Communication and mapping parameter objects (CiA 301 §7.5.2.35 ff.).
inline constexpr uint16_t kRpdoComm = 0x1400;
inline constexpr uint16_t kRpdoMap = 0x1600;
inline constexpr uint16_t kTpdoComm = 0x1800;
inline constexpr uint16_t kTpdoMap = 0x1A00;
inline constexpr uint16_t kCommCyclePeriod = 0x1006;    // uint32, us
inline constexpr uint16_t kConsumerHeartbeat = 0x1016;  // sub1: node << 16 | ms
inline constexpr uint16_t kProducerHeartbeat = 0x1017;  // uint16, ms
inline constexpr uint32_t kCobIdInvalid = 0x80000000u;  // bit 31: PDO does not exist

}  // namespace occ::canopen
