// CAN frames and the CANopen pre-defined connection set (CiA 301 §7.3.5).
//
// A CanFrame is the library's own value type (classic CAN, up to 8 data bytes); only the
// transports convert it to the kernel's struct can_frame. CANopen uses 11-bit ids only: a
// frame with a 29-bit id is marked `extended` and never taken for a CANopen object, however
// its low bits read (0x00000181 extended is not TPDO1 of node 1).
#pragma once

#include <array>
#include <cstdint>

namespace occ::canopen {

struct CanFrame {
  uint32_t id = 0;  // 11-bit identifier (29-bit if `extended`), or error class bits
  uint8_t dlc = 0;  // 0..8
  std::array<uint8_t, 8> data{};
  bool rtr = false;
  bool error = false;     // an error frame reported by the controller (CAN_ERR_FLAG)
  bool extended = false;  // 29-bit identifier (CAN_EFF_FLAG): not CANopen
};

// Function codes of the pre-defined connection set; COB-ID = code + node id.
namespace cob {
inline constexpr uint32_t kNmt = 0x000;
inline constexpr uint32_t kSync = 0x080;
inline constexpr uint32_t kEmcy = 0x080;  // + node id (1..127)
inline constexpr uint32_t kTpdo1 = 0x180;
inline constexpr uint32_t kRpdo1 = 0x200;
inline constexpr uint32_t kTpdo2 = 0x280;
inline constexpr uint32_t kRpdo2 = 0x300;
inline constexpr uint32_t kSdoTx = 0x580;  // server -> client (response)
inline constexpr uint32_t kSdoRx = 0x600;  // client -> server (request)
inline constexpr uint32_t kHeartbeat = 0x700;
}  // namespace cob

inline uint32_t FunctionCode(uint32_t id) { return id & 0x780; }
inline uint8_t NodeOf(uint32_t id) { return static_cast<uint8_t>(id & 0x7F); }

// Little-endian field access (CANopen is little-endian on the wire).
inline uint32_t GetLe(const uint8_t* p, int bytes) {
  uint32_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
inline void PutLe(uint8_t* p, uint32_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}

// Bits on the wire of a classic data frame with an 11-bit id and `data_bytes` bytes:
// 47 + 8n nominal (SOF..IFS); worst-case stuffing adds one bit per four of the
// 34 + 8n stuffed bits after the first. 8 bytes: 111 nominal, 135 worst (docs/DESIGN.md §5).
inline int FrameBitsNominal(int data_bytes) { return 47 + 8 * data_bytes; }
inline int FrameBitsWorstCase(int data_bytes) {
  return FrameBitsNominal(data_bytes) + (34 + 8 * data_bytes - 1) / 4;
}

}  // namespace occ::canopen
