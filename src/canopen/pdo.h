// Process data objects (CiA 301 §7.2.2): a mapping is a list of (index, subindex,
// bit length) entries, packed little-endian in order into at most 64 bits. The same
// mapping is written to the drive by SDO (0x1600/0x1A00 + n, value 0xIIIISSLL) and
// used by both sides to pack and unpack.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "canopen/frame.h"
#include "canopen/object_dictionary.h"

namespace occ::canopen {

struct PdoEntry {
  uint16_t index;
  uint8_t subindex;
  uint8_t bits;  // 8, 16 or 32
  // Mapping parameter value as stored in 0x16xx/0x1Axx.
  uint32_t Encoded() const {
    return (static_cast<uint32_t>(index) << 16) | (static_cast<uint32_t>(subindex) << 8) | bits;
  }
  static PdoEntry Decode(uint32_t v) {
    return {static_cast<uint16_t>(v >> 16), static_cast<uint8_t>(v >> 8), static_cast<uint8_t>(v)};
  }
};

struct PdoMapping {
  std::vector<PdoEntry> entries;
  int Bytes() const;
  bool Valid() const;  // bit lengths 8/16/32, total <= 64
};

// Packs `values` (one per entry, raw two's-complement bits) into a frame with `cob_id`.
CanFrame PackPdo(uint32_t cob_id, const PdoMapping& map, const std::vector<uint32_t>& values);
// Unpacks; nullopt if the frame's length does not match the mapping.
std::optional<std::vector<uint32_t>> UnpackPdo(const CanFrame& f, const PdoMapping& map);

// Drive side: packs the mapped objects of `od` / writes a received PDO into `od`.
CanFrame PackPdoFromDictionary(uint32_t cob_id, const PdoMapping& map, const ObjectDictionary& od);
bool UnpackPdoIntoDictionary(const CanFrame& f, const PdoMapping& map, ObjectDictionary& od);

// Sign-extends the low `bits` of `raw`.
inline int32_t SignExtend(uint32_t raw, int bits) {
  if (bits >= 32) return static_cast<int32_t>(raw);
  const uint32_t m = 1u << (bits - 1);
  raw &= (1u << bits) - 1;
  return static_cast<int32_t>((raw ^ m)) - static_cast<int32_t>(m);
}

}  // namespace occ::canopen
