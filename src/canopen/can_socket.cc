#include "canopen/can_socket.h"

#include <fcntl.h>
#include <libsocketcan.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/netlink.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "canopen/kernel_frame.h"

namespace occ::canopen {

namespace {

[[noreturn]] void ThrowErrno(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), what);
}

// Closes the descriptor unless released: the constructor's guard.
struct FdGuard {
  int fd;
  ~FdGuard() {
    if (fd >= 0) ::close(fd);
  }
  int Release() {
    const int f = fd;
    fd = -1;
    return f;
  }
};

}  // namespace

CanSocket::CanSocket(const CanSocketOptions& options) : options_(options) {
  FdGuard guard{::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW)};
  if (guard.fd < 0) ThrowErrno("socket(PF_CAN, SOCK_RAW, CAN_RAW)");
  if (options.interface.empty() || options.interface.size() >= IFNAMSIZ) {
    throw std::system_error(EINVAL, std::generic_category(), "interface name");
  }
  const unsigned index = ::if_nametoindex(options.interface.c_str());
  if (index == 0) ThrowErrno("if_nametoindex(" + options.interface + ")");
  // SO_RCVBUFFORCE lifts the rmem_max cap where we are privileged; else SO_RCVBUF.
  const int rcvbuf = options.receive_buffer_bytes;
  if (::setsockopt(guard.fd, SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf, sizeof rcvbuf) != 0 &&
      ::setsockopt(guard.fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf) != 0) {
    ThrowErrno("setsockopt(SO_RCVBUF)");
  }
  if (!options.accept_ids.empty()) {
    std::vector<can_filter> filters;
    for (uint32_t id : options.accept_ids) {
      // The mask includes the EFF and RTR flags: only standard-id data frames match.
      filters.push_back({id & CAN_SFF_MASK, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG});
    }
    if (::setsockopt(guard.fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                     static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0) {
      ThrowErrno("setsockopt(CAN_RAW_FILTER)");
    }
  }
  if (options.receive_error_frames) {
    const can_err_mask_t mask = CAN_ERR_MASK;
    if (::setsockopt(guard.fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof mask) != 0) {
      ThrowErrno("setsockopt(CAN_RAW_ERR_FILTER)");
    }
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(guard.fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ThrowErrno("bind(" + options.interface + ")");
  }
  fd_ = guard.Release();
}

CanSocket::~CanSocket() {
  if (fd_ >= 0) ::close(fd_);
}

can_frame ToKernel(const CanFrame& f) {
  can_frame k{};
  k.can_id = f.extended ? ((f.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (f.id & CAN_SFF_MASK);
  if (f.rtr) k.can_id |= CAN_RTR_FLAG;
  k.can_dlc = f.dlc > 8 ? 8 : f.dlc;
  std::memcpy(k.data, f.data.data(), k.can_dlc);
  return k;
}

CanFrame FromKernel(const can_frame& k) {
  CanFrame f;
  f.error = (k.can_id & CAN_ERR_FLAG) != 0;
  f.rtr = (k.can_id & CAN_RTR_FLAG) != 0;
  f.extended = !f.error && (k.can_id & CAN_EFF_FLAG) != 0;
  f.id =
      f.error ? (k.can_id & CAN_ERR_MASK) : (k.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK));
  f.dlc = k.can_dlc > 8 ? 8 : k.can_dlc;
  std::memcpy(f.data.data(), k.data, f.dlc);
  return f;
}

namespace {

SendResult Classify(int err) {
  return (err == ENOBUFS || err == EAGAIN || err == EWOULDBLOCK) ? SendResult::kQueueFull
                                                                 : SendResult::kError;
}

}  // namespace

SendResult CanSocket::Send(const CanFrame& f) {
  const can_frame k = ToKernel(f);
  const ssize_t n = ::write(fd_, &k, sizeof k);
  if (n == static_cast<ssize_t>(sizeof k)) return SendResult::kOk;
  return n < 0 ? Classify(errno) : SendResult::kError;
}

size_t CanSocket::SendMany(const std::vector<CanFrame>& frames, SendResult* failure) {
  size_t sent = 0;
  while (sent < frames.size()) {
    const size_t n = std::min<size_t>(frames.size() - sent, kBatch);
    can_frame k[kBatch];
    iovec iov[kBatch];
    mmsghdr msgs[kBatch];
    for (size_t i = 0; i < n; ++i) {
      k[i] = ToKernel(frames[sent + i]);
      iov[i] = {&k[i], sizeof k[i]};
      msgs[i] = {};
      msgs[i].msg_hdr.msg_iov = &iov[i];
      msgs[i].msg_hdr.msg_iovlen = 1;
    }
    const int r = ::sendmmsg(fd_, msgs, static_cast<unsigned>(n), MSG_DONTWAIT);
    if (r < 0) {
      *failure = Classify(errno);
      return sent;
    }
    sent += static_cast<size_t>(r);
    // A short count means the next frame failed; its error shows on the retry.
  }
  return sent;
}

std::optional<CanFrame> CanSocket::Receive() {
  if (rx_next_ < rx_.size()) return rx_[rx_next_++];
  rx_.clear();
  rx_next_ = 0;
  if (rx_drained_) {
    // Empty a moment ago: report "nothing" once instead of paying a system call; the
    // caller polls the descriptor again and comes back when frames are waiting.
    rx_drained_ = false;
    return std::nullopt;
  }
  can_frame k[kBatch];
  iovec iov[kBatch];
  mmsghdr msgs[kBatch];
  for (int i = 0; i < kBatch; ++i) {
    iov[i] = {&k[i], sizeof k[i]};
    msgs[i] = {};
    msgs[i].msg_hdr.msg_iov = &iov[i];
    msgs[i].msg_hdr.msg_iovlen = 1;
  }
  const int r = ::recvmmsg(fd_, msgs, kBatch, MSG_DONTWAIT, nullptr);
  if (r <= 0) return std::nullopt;
  for (int i = 0; i < r; ++i) {
    if (msgs[i].msg_len == sizeof(can_frame)) rx_.push_back(FromKernel(k[i]));
  }
  rx_drained_ = r < kBatch;
  if (rx_.empty()) return std::nullopt;
  return rx_[rx_next_++];
}

BusStatus CanSocket::ReadStatus() {
  BusStatus s;
  if (options_.virtual_bus) return s;
  int state = 0;
  if (can_get_state(options_.interface.c_str(), &state) == 0) {
    switch (state) {
      case CAN_STATE_ERROR_ACTIVE:
        s.state = BusState::kErrorActive;
        break;
      case CAN_STATE_ERROR_WARNING:
        s.state = BusState::kErrorWarning;
        break;
      case CAN_STATE_ERROR_PASSIVE:
        s.state = BusState::kErrorPassive;
        break;
      case CAN_STATE_BUS_OFF:
        s.state = BusState::kBusOff;
        break;
      case CAN_STATE_STOPPED:
        s.state = BusState::kStopped;
        break;
      default:
        break;
    }
  }
  can_berr_counter bc{};
  if (can_get_berr_counter(options_.interface.c_str(), &bc) == 0) {
    s.tx_errors = bc.txerr;
    s.rx_errors = bc.rxerr;
  }
  return s;
}

bool CanSocket::RestartBus() {
  if (options_.virtual_bus) return false;
  return can_do_restart(options_.interface.c_str()) == 0;
}

bool IsHardwareInterface(const std::string& interface, const std::string& sysfs_net) {
  if (interface.empty() || interface.find('/') != std::string::npos) return false;
  struct stat st {};
  return ::stat((sysfs_net + "/" + interface + "/device").c_str(), &st) == 0;
}

void ConfigureCanInterface(const std::string& interface, uint32_t bitrate, uint32_t restart_ms) {
  const char* name = interface.c_str();
  if (can_do_stop(name) != 0) throw std::runtime_error("can_do_stop(" + interface + ") failed");
  // On failure the interface is started again as it was, not left down.
  if (can_set_bitrate(name, bitrate) != 0) {
    can_do_start(name);
    throw std::runtime_error("can_set_bitrate(" + interface + ", " + std::to_string(bitrate) +
                             ") failed (a vcan interface needs --virtual-bus)");
  }
  if (can_set_restart_ms(name, restart_ms) != 0) {
    can_do_start(name);
    throw std::runtime_error("can_set_restart_ms(" + interface + ") failed");
  }
  if (can_do_start(name) != 0) throw std::runtime_error("can_do_start(" + interface + ") failed");
}

}  // namespace occ::canopen
