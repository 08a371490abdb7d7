// The frame transport every CANopen user talks through: SocketCAN (CanSocket) on a
// robot or in the VM tests, MemoryBus endpoints in unit tests. Non-blocking both ways.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "canopen/frame.h"

namespace occ::canopen {

enum class SendResult {
  kOk,
  kQueueFull,  // transmit queue full (ENOBUFS/EAGAIN): frame dropped, try next cycle
  kError,      // interface down or other failure
};

// Controller state as reported by the interface (linux/can/netlink.h CAN_STATE_*).
// Names in ToString (memory_bus.cc), in this order.
enum class BusState { kErrorActive, kErrorWarning, kErrorPassive, kBusOff, kStopped, kUnknown };
const char* ToString(BusState s);

struct BusStatus {
  BusState state = BusState::kUnknown;
  int tx_errors = -1;  // -1 where the interface cannot tell (vcan)
  int rx_errors = -1;
};

class FrameTransport {
 public:
  virtual ~FrameTransport() = default;
  virtual SendResult Send(const CanFrame& f) = 0;
  // Sends `frames` in order and stops at the first failure, whose result goes to
  // `*failure`. Returns how many were sent. CanSocket does it in one system call.
  virtual size_t SendMany(const std::vector<CanFrame>& frames, SendResult* failure) {
    for (size_t i = 0; i < frames.size(); ++i) {
      const SendResult r = Send(frames[i]);
      if (r != SendResult::kOk) {
        *failure = r;
        return i;
      }
    }
    return frames.size();
  }
  // The next received frame, or nullopt if none is waiting (never blocks).
  virtual std::optional<CanFrame> Receive() = 0;
  // Descriptor to poll for readability; -1 if there is none.
  virtual int fd() const { return -1; }
  virtual BusStatus ReadStatus() { return {}; }
  // Restarts a controller in bus-off; false where not supported or failed.
  virtual bool RestartBus() { return false; }
};

}  // namespace occ::canopen
