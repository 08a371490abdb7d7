// Encoding and decoding of the CANopen services OCC uses (CiA 301): NMT, SYNC,
// heartbeat, EMCY and expedited SDO. Pure functions, no state, no clock.
#pragma once

#include <cstdint>
#include <optional>

#include "canopen/frame.h"

namespace occ::canopen {

// NMT command specifiers (CiA 301 §7.2.8.3.1).
enum class NmtCommand : uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};

// NMT states as carried in heartbeat messages.
enum class NmtState : uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};

struct NmtMessage {
  NmtCommand command;
  uint8_t node;  // 0 = all nodes
};

CanFrame MakeNmt(NmtCommand command, uint8_t node);
std::optional<NmtMessage> ParseNmt(const CanFrame& f);

CanFrame MakeSync();
bool IsSync(const CanFrame& f);

CanFrame MakeHeartbeat(uint8_t node, NmtState state);
struct Heartbeat {
  uint8_t node;
  NmtState state;
};
std::optional<Heartbeat> ParseHeartbeat(const CanFrame& f);

// EMCY (CiA 301 §7.2.7): error code, error register 0x1001, 5 manufacturer bytes.
struct Emcy {
  uint8_t node = 0;
  uint16_t error_code = 0;  // 0x0000 = error reset / no error
  uint8_t error_register = 0;
  std::array<uint8_t, 5> manufacturer{};
};
CanFrame MakeEmcy(const Emcy& e);
std::optional<Emcy> ParseEmcy(const CanFrame& f);

// EMCY error codes used by the drives (CiA 301 Table 21, CiA 402 Annex).
namespace emcy {
inline constexpr uint16_t kNoError = 0x0000;
inline constexpr uint16_t kGeneric = 0x1000;
inline constexpr uint16_t kOverCurrent = 0x2310;
inline constexpr uint16_t kHeartbeatError = 0x8130;  // life guard / heartbeat consumer
inline constexpr uint16_t kCanBusOffRecovered = 0x8140;
}  // namespace emcy

// Expedited SDO (CiA 301 §7.2.4.3). One request frame, one response frame.
enum class SdoKind : uint8_t {
  kDownloadRequest,   // client -> server, value of 1..4 bytes
  kDownloadResponse,  // server -> client
  kUploadRequest,     // client -> server
  kUploadResponse,    // server -> client, value of 1..4 bytes
  kAbort,             // either direction, `value` holds the abort code
};

struct Sdo {
  SdoKind kind = SdoKind::kUploadRequest;
  uint16_t index = 0;
  uint8_t subindex = 0;
  uint32_t value = 0;
  uint8_t size = 0;  // bytes of `value` (1..4) for download request / upload response
};

// Frames a request (to the server, COB-ID 0x600 + node) or a response (0x580 + node).
CanFrame MakeSdo(uint8_t node, const Sdo& sdo);
// Parses a frame on either SDO channel; nullopt for segmented/block transfers or junk.
std::optional<Sdo> ParseSdo(const CanFrame& f);

// SDO abort codes (CiA 301 Table 22).
namespace sdo_abort {
inline constexpr uint32_t kTimeout = 0x05040000;
inline constexpr uint32_t kUnknownCommand = 0x05040001;
inline constexpr uint32_t kUnsupportedAccess = 0x06010000;
inline constexpr uint32_t kReadOnly = 0x06010002;
inline constexpr uint32_t kNoObject = 0x06020000;
inline constexpr uint32_t kLengthMismatch = 0x06070010;
inline constexpr uint32_t kNoSubindex = 0x06090011;
inline constexpr uint32_t kValueRange = 0x06090030;
inline constexpr uint32_t kGeneral = 0x08000000;
inline constexpr uint32_t kWrongState = 0x08000022;
}  // namespace sdo_abort

}  // namespace occ::canopen
