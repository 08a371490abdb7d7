#include "canopen/pdo.h"

namespace occ::canopen {

int PdoMapping::Bytes() const {
  int bits = 0;
  for (const PdoEntry& e : entries) bits += e.bits;
  return (bits + 7) / 8;
}

bool PdoMapping::Valid() const {
  int bits = 0;
  for (const PdoEntry& e : entries) {
    if (e.bits != 8 && e.bits != 16 && e.bits != 32) return false;
    bits += e.bits;
  }
  return bits <= 64;
}

CanFrame PackPdo(uint32_t cob_id, const PdoMapping& map, const std::vector<uint32_t>& values) {
  CanFrame f;
  f.id = cob_id;
  f.dlc = static_cast<uint8_t>(map.Bytes());
  int offset = 0;
  for (size_t i = 0; i < map.entries.size() && i < values.size(); ++i) {
    const int bytes = map.entries[i].bits / 8;
    if (offset + bytes > 8) break;
    PutLe(&f.data[offset], values[i], bytes);
    offset += bytes;
  }
  return f;
}

std::optional<std::vector<uint32_t>> UnpackPdo(const CanFrame& f, const PdoMapping& map) {
  if (f.error || f.rtr || f.dlc != map.Bytes() || !map.Valid()) return std::nullopt;
  std::vector<uint32_t> values;
  values.reserve(map.entries.size());
  int offset = 0;
  for (const PdoEntry& e : map.entries) {
    values.push_back(GetLe(&f.data[offset], e.bits / 8));
    offset += e.bits / 8;
  }
  return values;
}

CanFrame PackPdoFromDictionary(uint32_t cob_id, const PdoMapping& map, const ObjectDictionary& od) {
  std::vector<uint32_t> values;
  for (const PdoEntry& e : map.entries) values.push_back(od.Get(e.index, e.subindex));
  return PackPdo(cob_id, map, values);
}

bool UnpackPdoIntoDictionary(const CanFrame& f, const PdoMapping& map, ObjectDictionary& od) {
  const auto values = UnpackPdo(f, map);
  if (!values) return false;
  for (size_t i = 0; i < values->size(); ++i) {
    od.Set(map.entries[i].index, map.entries[i].subindex, (*values)[i]);
  }
  return true;
}

}  // namespace occ::canopen
