// Expedited SDO client for one server node: a queue of downloads and uploads, one
// outstanding at a time (CiA 301 allows no more per channel), each with a timeout.
// Pure: the caller feeds frames and time, and sends what Poll() returns.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>

#include "canopen/codec.h"
#include "canopen/object_dictionary.h"

namespace occ::canopen {

class SdoClient {
 public:
  SdoClient(uint8_t node, int64_t timeout_us) : node_(node), timeout_us_(timeout_us) {}

  void Download(uint16_t index, uint8_t sub, uint32_t value, uint8_t size);
  void Upload(uint16_t index, uint8_t sub);
  // Drops every queued request and any failure (e.g. before re-configuring a node).
  void Reset();

  // The next frame to send now, if any: a new request when idle, or an abort when the
  // outstanding one timed out (which also marks the client failed).
  std::optional<CanFrame> Poll(int64_t now_us);
  // Consumes a response on this node's SDO channel; false if the frame is not one.
  bool OnFrame(const CanFrame& f);

  bool Busy() const { return outstanding_.has_value() || !queue_.empty(); }
  bool Failed() const { return failed_; }
  // "0x6060:00 abort 0x06090030" for the first failure.
  const std::string& failure() const { return failure_; }
  // Values of completed uploads.
  std::optional<uint32_t> Uploaded(uint16_t index, uint8_t sub) const;

 private:
  uint8_t node_;
  int64_t timeout_us_;
  std::deque<Sdo> queue_;
  std::optional<Sdo> outstanding_;
  int64_t sent_us_ = 0;
  bool failed_ = false;
  std::string failure_;
  std::map<ObjectKey, uint32_t> uploaded_;
};

}  // namespace occ::canopen
