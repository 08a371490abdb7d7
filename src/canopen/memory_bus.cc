#include "canopen/memory_bus.h"

#include <algorithm>
#include <array>

#include "common/enum_names.h"

namespace occ::canopen {
namespace {

// In the order of BusState.
constexpr std::array<const char*, 6> kBusStateNames = {
    "error-active", "error-warning", "error-passive", "bus-off", "stopped", "unknown"};

}  // namespace

const char* ToString(BusState s) { return EnumName(s, kBusStateNames, "unknown"); }

MemoryEndpoint::~MemoryEndpoint() { bus_->Detach(this); }

SendResult MemoryEndpoint::Send(const CanFrame& f) {
  if (tx_full_) return SendResult::kQueueFull;
  if (status_.state == BusState::kBusOff) return SendResult::kError;
  ++sent_;
  bus_->Deliver(this, f);
  return SendResult::kOk;
}

std::optional<CanFrame> MemoryEndpoint::Receive() {
  if (rx_.empty()) return std::nullopt;
  CanFrame f = rx_.front();
  rx_.pop_front();
  return f;
}

bool MemoryEndpoint::RestartBus() {
  ++restarts_;
  if (!restart_works_) return false;
  status_ = {BusState::kErrorActive, 0, 0};
  return true;
}

std::unique_ptr<MemoryEndpoint> MemoryBus::Attach() {
  auto e = std::make_unique<MemoryEndpoint>(this);
  endpoints_.push_back(e.get());
  return e;
}

void MemoryBus::Deliver(const MemoryEndpoint* from, const CanFrame& f) {
  log_.push_back(f);
  for (MemoryEndpoint* e : endpoints_) {
    if (e != from) e->rx_.push_back(f);
  }
}

void MemoryBus::Detach(const MemoryEndpoint* e) {
  endpoints_.erase(std::remove(endpoints_.begin(), endpoints_.end(), e), endpoints_.end());
}

}  // namespace occ::canopen
