#include "canopen/sdo_client.h"

#include <cstdio>

namespace occ::canopen {

namespace {
std::string Describe(uint16_t index, uint8_t sub, const char* what, uint32_t code) {
  char buf[80];
  std::snprintf(buf, sizeof buf, "0x%04X:%02X %s 0x%08X", index, sub, what, code);
  return buf;
}
}  // namespace

void SdoClient::Download(uint16_t index, uint8_t sub, uint32_t value, uint8_t size) {
  Sdo s;
  s.kind = SdoKind::kDownloadRequest;
  s.index = index;
  s.subindex = sub;
  s.value = value;
  s.size = size;
  queue_.push_back(s);
}

void SdoClient::Upload(uint16_t index, uint8_t sub) {
  Sdo s;
  s.kind = SdoKind::kUploadRequest;
  s.index = index;
  s.subindex = sub;
  queue_.push_back(s);
}

void SdoClient::Reset() {
  queue_.clear();
  outstanding_.reset();
  failed_ = false;
  failure_.clear();
}

std::optional<CanFrame> SdoClient::Poll(int64_t now_us) {
  if (failed_) return std::nullopt;
  if (outstanding_) {
    if (now_us - sent_us_ < timeout_us_) return std::nullopt;
    Sdo abort;
    abort.kind = SdoKind::kAbort;
    abort.index = outstanding_->index;
    abort.subindex = outstanding_->subindex;
    abort.value = sdo_abort::kTimeout;
    failed_ = true;
    failure_ = Describe(abort.index, abort.subindex, "timeout", sdo_abort::kTimeout);
    outstanding_.reset();
    queue_.clear();
    // The abort goes to the server, on the request channel.
    CanFrame f = MakeSdo(node_, abort);
    f.id = cob::kSdoRx + node_;
    return f;
  }
  if (queue_.empty()) return std::nullopt;
  outstanding_ = queue_.front();
  queue_.pop_front();
  sent_us_ = now_us;
  return MakeSdo(node_, *outstanding_);
}

bool SdoClient::OnFrame(const CanFrame& f) {
  if (f.id != cob::kSdoTx + node_) return false;
  const std::optional<Sdo> r = ParseSdo(f);
  if (!r || !outstanding_ || r->index != outstanding_->index ||
      r->subindex != outstanding_->subindex) {
    return true;  // ours, but stale or malformed: ignore
  }
  const bool want_upload = outstanding_->kind == SdoKind::kUploadRequest;
  if (r->kind == SdoKind::kAbort) {
    failed_ = true;
    failure_ = Describe(r->index, r->subindex, "abort", r->value);
    queue_.clear();
  } else if (want_upload && r->kind == SdoKind::kUploadResponse) {
    uploaded_[{r->index, r->subindex}] = r->value;
  } else if (!want_upload && r->kind == SdoKind::kDownloadResponse) {
    // confirmed
  } else {
    return true;
  }
  outstanding_.reset();
  return true;
}

std::optional<uint32_t> SdoClient::Uploaded(uint16_t index, uint8_t sub) const {
  auto it = uploaded_.find({index, sub});
  if (it == uploaded_.end()) return std::nullopt;
  return it->second;
}

}  // namespace occ::canopen
