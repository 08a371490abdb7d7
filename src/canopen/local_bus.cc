#include "canopen/local_bus.h"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "canopen/kernel_frame.h"

namespace occ::canopen {

namespace {

constexpr char kPrefix[] = "local:";
constexpr int kBufferBytes = 1 << 20;

// An abstract address: sun_path starts with NUL, the name follows without a terminator.
socklen_t AbstractAddress(const std::string& name, sockaddr_un* addr) {
  *addr = {};
  addr->sun_family = AF_UNIX;
  std::memcpy(addr->sun_path + 1, name.data(), name.size());
  return static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + name.size());
}

}  // namespace

bool IsLocalBus(const std::string& interface, std::string* bus) {
  if (interface.rfind(kPrefix, 0) != 0) return false;
  if (bus) *bus = interface.substr(sizeof kPrefix - 1);
  return true;
}

LocalBus::LocalBus(const std::string& bus, LocalBusRole role) {
  const std::string base = "occ-can/" + bus + "/";
  const bool master = role == LocalBusRole::kMaster;
  own_ = base + (master ? "master" : "devices");
  peer_ = base + (master ? "devices" : "master");
  const std::string what = "local CAN bus '" + bus + "': ";
  if (bus.empty() || own_.size() + 1 > sizeof(sockaddr_un::sun_path)) {
    throw std::system_error(EINVAL, std::generic_category(), what + "bus name");
  }
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), what + "socket");
  sockaddr_un addr;
  const socklen_t len = AbstractAddress(own_, &addr);
  const int buffer = kBufferBytes;
  if (::setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &buffer, sizeof buffer) != 0 ||
      ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), len) != 0) {
    const int err = errno;
    ::close(fd_);
    throw std::system_error(
        err, std::generic_category(),
        what + "bind @" + own_ + (err == EADDRINUSE ? " (another process holds this side)" : ""));
  }
  Connect();
}

LocalBus::~LocalBus() { ::close(fd_); }

bool LocalBus::Connect() {
  sockaddr_un addr;
  const socklen_t len = AbstractAddress(peer_, &addr);
  connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&addr), len) == 0;
  return connected_;
}

SendResult LocalBus::Send(const CanFrame& f) {
  if (!connected_ && !Connect()) return SendResult::kError;
  const can_frame k = ToKernel(f);
  if (::send(fd_, &k, sizeof k, MSG_DONTWAIT) == static_cast<ssize_t>(sizeof k)) {
    return SendResult::kOk;
  }
  if (errno == EAGAIN || errno == EWOULDBLOCK) return SendResult::kQueueFull;
  // The other side is gone (ECONNREFUSED): it may be back under the same address.
  if (Connect() && ::send(fd_, &k, sizeof k, MSG_DONTWAIT) == static_cast<ssize_t>(sizeof k)) {
    return SendResult::kOk;
  }
  return SendResult::kError;
}

std::optional<CanFrame> LocalBus::Receive() {
  for (;;) {
    can_frame k{};
    sockaddr_un from{};
    socklen_t from_len = sizeof from;
    const ssize_t n =
        ::recvfrom(fd_, &k, sizeof k, MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from), &from_len);
    if (n < 0) return std::nullopt;
    const size_t name_len = from_len - offsetof(sockaddr_un, sun_path);
    const bool from_peer = name_len == peer_.size() + 1 && from.sun_path[0] == '\0' &&
                           std::memcmp(from.sun_path + 1, peer_.data(), peer_.size()) == 0;
    if (n == static_cast<ssize_t>(sizeof k) && from_peer) return FromKernel(k);
    ++foreign_;
  }
}

}  // namespace occ::canopen
