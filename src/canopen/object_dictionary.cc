#include "canopen/object_dictionary.h"

namespace occ::canopen {

void ObjectDictionary::Add(uint16_t index, uint8_t sub, uint8_t size, uint32_t value, Access access,
                           std::function<uint32_t(uint32_t)> validate) {
  ObjectEntry e;
  e.value = value;
  e.size = size;
  e.access = access;
  e.validate = std::move(validate);
  entries_[{index, sub}] = std::move(e);
}

bool ObjectDictionary::Has(uint16_t index, uint8_t sub) const {
  return entries_.count({index, sub}) != 0;
}

uint32_t ObjectDictionary::Get(uint16_t index, uint8_t sub) const {
  auto it = entries_.find({index, sub});
  return it == entries_.end() ? 0 : it->second.value;
}

void ObjectDictionary::Set(uint16_t index, uint8_t sub, uint32_t value) {
  auto it = entries_.find({index, sub});
  if (it != entries_.end()) it->second.value = value;
}

std::optional<uint8_t> ObjectDictionary::SizeOf(uint16_t index, uint8_t sub) const {
  auto it = entries_.find({index, sub});
  if (it == entries_.end()) return std::nullopt;
  return it->second.size;
}

uint32_t ObjectDictionary::Write(uint16_t index, uint8_t sub, uint32_t value, uint8_t size) {
  auto it = entries_.find({index, sub});
  if (it == entries_.end()) {
    // Distinguish a missing object from a missing subindex (CiA 301 Table 22).
    auto lo = entries_.lower_bound({index, 0});
    return (lo != entries_.end() && lo->first.index == index) ? sdo_abort::kNoSubindex
                                                              : sdo_abort::kNoObject;
  }
  ObjectEntry& e = it->second;
  if (e.access == Access::kReadOnly) return sdo_abort::kReadOnly;
  if (size != 0 && size != e.size) return sdo_abort::kLengthMismatch;
  if (e.size < 4) value &= (1u << (8 * e.size)) - 1;
  if (e.validate) {
    const uint32_t abort = e.validate(value);
    if (abort != 0) return abort;
  }
  e.value = value;
  if (on_write) on_write(index, sub);
  return 0;
}

std::optional<CanFrame> ServeSdo(ObjectDictionary& od, uint8_t node, const CanFrame& request) {
  if (request.id != cob::kSdoRx + node) return std::nullopt;
  Sdo reply;
  const std::optional<Sdo> req = ParseSdo(request);
  if (!req) {
    reply.kind = SdoKind::kAbort;
    reply.index = static_cast<uint16_t>(GetLe(&request.data[1], 2));
    reply.subindex = request.data[3];
    reply.value = sdo_abort::kUnknownCommand;
    return MakeSdo(node, reply);
  }
  reply.index = req->index;
  reply.subindex = req->subindex;
  if (req->kind == SdoKind::kDownloadRequest) {
    const uint32_t abort = od.Write(req->index, req->subindex, req->value, req->size);
    reply.kind = abort == 0 ? SdoKind::kDownloadResponse : SdoKind::kAbort;
    reply.value = abort;
  } else if (req->kind == SdoKind::kUploadRequest) {
    const std::optional<uint8_t> size = od.SizeOf(req->index, req->subindex);
    if (size) {
      reply.kind = SdoKind::kUploadResponse;
      reply.value = od.Get(req->index, req->subindex);
      reply.size = *size;
    } else {
      reply.kind = SdoKind::kAbort;
      reply.value = sdo_abort::kNoObject;
    }
  } else if (req->kind == SdoKind::kAbort) {
    return std::nullopt;  // client gave up: nothing to answer
  } else {
    reply.kind = SdoKind::kAbort;
    reply.value = sdo_abort::kUnknownCommand;
  }
  return MakeSdo(node, reply);
}

}  // namespace occ::canopen
