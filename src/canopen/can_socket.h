// RAII SocketCAN raw socket (linux/can/raw.h) bound to one interface, and the
// libsocketcan calls that configure and supervise the interface.
//
// CanSocket owns its descriptor from the first line of its constructor: a failing
// setsockopt or bind closes it. The socket is non-blocking; a full transmit queue
// (ENOBUFS, EAGAIN) is reported as SendResult::kQueueFull, never waited on. Error
// frames (CAN_ERR_FLAG) are received with CanFrame::error set. SO_RCVBUF is enlarged
// because a 1000-frame burst overruns the default buffer (docs/DESIGN.md §5).
//
// With `virtual_bus` (vcan) the libsocketcan state/counter/restart calls are skipped:
// vcan has no link data for them. `accept_ids` installs CAN_RAW_FILTER: the kernel then
// delivers only data frames with those 11-bit ids (never 29-bit ones, never remote
// frames), so a busy bus costs the reader nothing for frames that are not its own.
#pragma once

#include <string>
#include <vector>

#include "canopen/transport.h"

namespace occ::canopen {

struct CanSocketOptions {
  std::string interface = "can0";
  bool virtual_bus = false;
  int receive_buffer_bytes = 1 << 20;
  bool receive_error_frames = true;
  std::vector<uint32_t> accept_ids;  // empty: every frame
};

class CanSocket : public FrameTransport {
 public:
  // Throws std::system_error naming the step that failed (start-up only).
  explicit CanSocket(const CanSocketOptions& options);
  ~CanSocket() override;
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;

  SendResult Send(const CanFrame& f) override;
  size_t SendMany(const std::vector<CanFrame>& frames, SendResult* failure) override;
  // Reads up to kBatch frames per system call (recvmmsg) and hands them out one by one.
  std::optional<CanFrame> Receive() override;
  int fd() const override { return fd_; }
  BusStatus ReadStatus() override;
  bool RestartBus() override;
  const std::string& interface() const { return options_.interface; }

 private:
  static constexpr int kBatch = 32;
  CanSocketOptions options_;
  int fd_ = -1;
  std::vector<CanFrame> rx_;  // frames read but not handed out yet
  size_t rx_next_ = 0;
  bool rx_drained_ = false;  // the last batch was short: the queue was empty
};

// True if `interface` is backed by hardware (it has a device in sysfs: a CAN controller
// or USB adapter), false for vcan, vxcan and names that do not exist. Emulators refuse
// hardware: frames they send there would reach a real robot's drives. `sysfs_net` is
// where the kernel lists interfaces (tests give a folder of their own).
bool IsHardwareInterface(const std::string& interface,
                         const std::string& sysfs_net = "/sys/class/net");

// Sets bitrate and restart-ms (interface stopped, configured, started again) with
// libsocketcan. Throws std::runtime_error naming the call that failed. Not for vcan.
void ConfigureCanInterface(const std::string& interface, uint32_t bitrate, uint32_t restart_ms);

}  // namespace occ::canopen
