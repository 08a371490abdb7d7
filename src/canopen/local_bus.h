// A CAN bus between two processes of one network namespace, for running the real motor
// bridge against emulated drives on a host without vcan (the graph tests). Interface
// names of the form "local:NAME" select it in occ_motor_bridge and occ_can_emulator.
//
//   occ_motor_bridge (master) <-- struct can_frame datagrams --> occ_can_emulator (devices)
//        @occ-can/NAME/master                                       @occ-can/NAME/devices
//
// Each side binds an abstract Unix datagram address and connects to the other's. Abstract
// addresses belong to the network namespace, so the bus cannot leave it and nothing on it
// can reach hardware. Connecting both ways lifts the kernel's queue limit of 10 datagrams
// for unconnected senders (net.unix.max_dgram_qlen); only the socket buffers bound it.
// A side that restarts binds the same address again and the other reconnects on its next
// send. Frames from any other sender are dropped and counted. Non-blocking both ways.
#pragma once

#include <cstdint>
#include <string>

#include "canopen/transport.h"

namespace occ::canopen {

enum class LocalBusRole { kMaster, kDevices };

// "local:NAME" -> true and NAME in `*bus` (if given).
bool IsLocalBus(const std::string& interface, std::string* bus = nullptr);

class LocalBus : public FrameTransport {
 public:
  // Throws std::system_error naming the bus and the step that failed; EADDRINUSE means
  // another process already holds this role on the bus.
  LocalBus(const std::string& bus, LocalBusRole role);
  ~LocalBus() override;
  LocalBus(const LocalBus&) = delete;
  LocalBus& operator=(const LocalBus&) = delete;

  // kError while the other side is absent (the frame is lost, as on a bus nobody ACKs).
  SendResult Send(const CanFrame& f) override;
  std::optional<CanFrame> Receive() override;
  int fd() const override { return fd_; }

  int64_t foreign_frames() const { return foreign_; }

 private:
  bool Connect();

  std::string own_;   // abstract address, without the leading NUL
  std::string peer_;  // the other side's
  int fd_ = -1;
  bool connected_ = false;
  int64_t foreign_ = 0;
};

}  // namespace occ::canopen
