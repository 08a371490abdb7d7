#include "canopen/codec.h"

namespace occ::canopen {

CanFrame MakeNmt(NmtCommand command, uint8_t node) {
  CanFrame f;
  f.id = cob::kNmt;
  f.dlc = 2;
  f.data[0] = static_cast<uint8_t>(command);
  f.data[1] = node;
  return f;
}

std::optional<NmtMessage> ParseNmt(const CanFrame& f) {
  if (f.error || f.rtr || f.id != cob::kNmt || f.dlc != 2) return std::nullopt;
  switch (f.data[0]) {
    case 0x01:
    case 0x02:
    case 0x80:
    case 0x81:
    case 0x82:
      return NmtMessage{static_cast<NmtCommand>(f.data[0]), f.data[1]};
    default:
      return std::nullopt;
  }
}

CanFrame MakeSync() {
  CanFrame f;
  f.id = cob::kSync;
  f.dlc = 0;
  return f;
}

bool IsSync(const CanFrame& f) { return !f.error && !f.rtr && f.id == cob::kSync && f.dlc <= 1; }

CanFrame MakeHeartbeat(uint8_t node, NmtState state) {
  CanFrame f;
  f.id = cob::kHeartbeat + node;
  f.dlc = 1;
  f.data[0] = static_cast<uint8_t>(state);
  return f;
}

std::optional<Heartbeat> ParseHeartbeat(const CanFrame& f) {
  if (f.error || f.rtr || FunctionCode(f.id) != cob::kHeartbeat || NodeOf(f.id) == 0 ||
      f.dlc != 1) {
    return std::nullopt;
  }
  const uint8_t s = f.data[0] & 0x7F;
  if (s != 0x00 && s != 0x04 && s != 0x05 && s != 0x7F) return std::nullopt;
  return Heartbeat{NodeOf(f.id), static_cast<NmtState>(s)};
}

CanFrame MakeEmcy(const Emcy& e) {
  CanFrame f;
  f.id = cob::kEmcy + e.node;
  f.dlc = 8;
  PutLe(&f.data[0], e.error_code, 2);
  f.data[2] = e.error_register;
  for (int i = 0; i < 5; ++i) f.data[3 + i] = e.manufacturer[i];
  return f;
}

std::optional<Emcy> ParseEmcy(const CanFrame& f) {
  if (f.error || f.rtr || FunctionCode(f.id) != cob::kEmcy || NodeOf(f.id) == 0 || f.dlc != 8) {
    return std::nullopt;
  }
  Emcy e;
  e.node = NodeOf(f.id);
  e.error_code = static_cast<uint16_t>(GetLe(&f.data[0], 2));
  e.error_register = f.data[2];
  for (int i = 0; i < 5; ++i) e.manufacturer[i] = f.data[3 + i];
  return e;
}

namespace {

// Command specifier byte layout (CiA 301 §7.2.4.3.3 ff.): ccs/scs in bits 7..5,
// n (unused bytes) in bits 3..2, e (expedited) bit 1, s (size indicated) bit 0.
constexpr uint8_t kCcsDownload = 1 << 5;
constexpr uint8_t kCcsUpload = 2 << 5;
constexpr uint8_t kScsUpload = 2 << 5;
constexpr uint8_t kScsDownload = 3 << 5;
constexpr uint8_t kCsAbort = 4 << 5;
constexpr uint8_t kExpedited = 0x02;
constexpr uint8_t kSizeIndicated = 0x01;

uint8_t ExpeditedByte(uint8_t cs, uint8_t size) {
  return static_cast<uint8_t>(cs | ((4 - size) << 2) | kExpedited | kSizeIndicated);
}

}  // namespace

CanFrame MakeSdo(uint8_t node, const Sdo& sdo) {
  CanFrame f;
  f.dlc = 8;
  const bool request = sdo.kind == SdoKind::kDownloadRequest || sdo.kind == SdoKind::kUploadRequest;
  f.id = (request ? cob::kSdoRx : cob::kSdoTx) + node;
  PutLe(&f.data[1], sdo.index, 2);
  f.data[3] = sdo.subindex;
  const uint8_t size = sdo.size < 1 ? 1 : (sdo.size > 4 ? 4 : sdo.size);
  switch (sdo.kind) {
    case SdoKind::kDownloadRequest:
      f.data[0] = ExpeditedByte(kCcsDownload, size);
      PutLe(&f.data[4], sdo.value, size);
      break;
    case SdoKind::kDownloadResponse:
      f.data[0] = kScsDownload;
      break;
    case SdoKind::kUploadRequest:
      f.data[0] = kCcsUpload;
      break;
    case SdoKind::kUploadResponse:
      f.data[0] = ExpeditedByte(kScsUpload, size);
      PutLe(&f.data[4], sdo.value, size);
      break;
    case SdoKind::kAbort:
      f.data[0] = kCsAbort;
      PutLe(&f.data[4], sdo.value, 4);
      break;
  }
  return f;
}

std::optional<Sdo> ParseSdo(const CanFrame& f) {
  const uint32_t fc = FunctionCode(f.id);
  if (f.error || f.rtr || f.dlc != 8 || (fc != cob::kSdoRx && fc != cob::kSdoTx)) {
    return std::nullopt;
  }
  const bool request = fc == cob::kSdoRx;
  Sdo s;
  s.index = static_cast<uint16_t>(GetLe(&f.data[1], 2));
  s.subindex = f.data[3];
  const uint8_t cs = f.data[0] & 0xE0;
  const bool expedited = (f.data[0] & kExpedited) != 0;
  const bool sized = (f.data[0] & kSizeIndicated) != 0;
  const uint8_t size = sized ? static_cast<uint8_t>(4 - ((f.data[0] >> 2) & 0x3)) : 4;
  if (cs == kCsAbort) {
    s.kind = SdoKind::kAbort;
    s.value = GetLe(&f.data[4], 4);
    s.size = 4;
    return s;
  }
  if (request && cs == kCcsDownload && expedited) {
    s.kind = SdoKind::kDownloadRequest;
  } else if (request && cs == kCcsUpload) {
    s.kind = SdoKind::kUploadRequest;
    return s;
  } else if (!request && cs == kScsDownload) {
    s.kind = SdoKind::kDownloadResponse;
    return s;
  } else if (!request && cs == kScsUpload && expedited) {
    s.kind = SdoKind::kUploadResponse;
  } else {
    return std::nullopt;  // segmented or block transfer: not part of the subset
  }
  s.size = size;
  s.value = GetLe(&f.data[4], size);
  return s;
}

}  // namespace occ::canopen
