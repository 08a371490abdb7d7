// A drive-side object dictionary (CiA 301 §7.4) of scalar entries of 1..4 bytes, and
// the expedited SDO server that reads and writes it. Entries may carry a validator
// (e.g. "mode of operation must be 9") and an on-write hook.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>

#include "canopen/codec.h"

namespace occ::canopen {

struct ObjectKey {
  uint16_t index;
  uint8_t subindex;
  bool operator<(const ObjectKey& o) const {
    return index != o.index ? index < o.index : subindex < o.subindex;
  }
};

enum class Access { kReadOnly, kReadWrite };

struct ObjectEntry {
  uint32_t value = 0;
  uint8_t size = 4;  // bytes
  Access access = Access::kReadWrite;
  // Returns an SDO abort code to refuse a write, 0 to accept it.
  std::function<uint32_t(uint32_t)> validate;
};

class ObjectDictionary {
 public:
  void Add(uint16_t index, uint8_t sub, uint8_t size, uint32_t value,
           Access access = Access::kReadWrite, std::function<uint32_t(uint32_t)> validate = {});
  bool Has(uint16_t index, uint8_t sub) const;
  // Value of an entry; 0 for a missing one (callers add what they read).
  uint32_t Get(uint16_t index, uint8_t sub) const;
  // Sets a value from the device side (no access check).
  void Set(uint16_t index, uint8_t sub, uint32_t value);
  std::optional<uint8_t> SizeOf(uint16_t index, uint8_t sub) const;

  // SDO-side write: 0 on success, else the abort code. `size` 0 = unspecified.
  uint32_t Write(uint16_t index, uint8_t sub, uint32_t value, uint8_t size);
  // Called after every successful SDO write.
  std::function<void(uint16_t index, uint8_t sub)> on_write;

 private:
  std::map<ObjectKey, ObjectEntry> entries_;
};

// Answers one SDO request frame addressed to `node`; nullopt if the frame is not one.
std::optional<CanFrame> ServeSdo(ObjectDictionary& od, uint8_t node, const CanFrame& request);

}  // namespace occ::canopen
