// An in-memory CAN bus for tests: every frame one endpoint sends is delivered to
// every other endpoint (never back to the sender), in order, immediately. Endpoints
// can be told to refuse transmission (full queue) and to report a bus state, and
// tests can inject frames (e.g. error frames) into one endpoint.
#pragma once

#include <deque>
#include <memory>
#include <vector>

#include "canopen/transport.h"

namespace occ::canopen {

class MemoryBus;

class MemoryEndpoint : public FrameTransport {
 public:
  // Use MemoryBus::Attach().
  explicit MemoryEndpoint(MemoryBus* bus) : bus_(bus) {}
  ~MemoryEndpoint() override;
  SendResult Send(const CanFrame& f) override;
  std::optional<CanFrame> Receive() override;
  BusStatus ReadStatus() override { return status_; }
  bool RestartBus() override;

  // Test controls.
  void Inject(const CanFrame& f) { rx_.push_back(f); }
  void set_tx_full(bool full) { tx_full_ = full; }
  void set_status(BusStatus s) { status_ = s; }
  // false: RestartBus() fails and the state stays as it is.
  void set_restart_works(bool w) { restart_works_ = w; }
  int restarts() const { return restarts_; }
  size_t pending() const { return rx_.size(); }
  int64_t sent() const { return sent_; }

 private:
  friend class MemoryBus;
  MemoryBus* bus_;
  std::deque<CanFrame> rx_;
  bool tx_full_ = false;
  BusStatus status_{BusState::kErrorActive, 0, 0};
  int restarts_ = 0;
  bool restart_works_ = true;
  int64_t sent_ = 0;
};

class MemoryBus {
 public:
  MemoryBus() = default;
  MemoryBus(const MemoryBus&) = delete;
  MemoryBus& operator=(const MemoryBus&) = delete;
  // The bus must outlive its endpoints.
  std::unique_ptr<MemoryEndpoint> Attach();
  // Every frame sent on the bus, in order (for frame-level assertions).
  const std::vector<CanFrame>& log() const { return log_; }
  void ClearLog() { log_.clear(); }

 private:
  friend class MemoryEndpoint;
  void Deliver(const MemoryEndpoint* from, const CanFrame& f);
  void Detach(const MemoryEndpoint* e);
  std::vector<MemoryEndpoint*> endpoints_;
  std::vector<CanFrame> log_;
};

}  // namespace occ::canopen
