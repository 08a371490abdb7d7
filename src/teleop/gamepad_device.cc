#include "teleop/gamepad_device.h"

#include <fcntl.h>
#include <libevdev/libevdev.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace occ::teleop {
namespace {

// Owns a descriptor until released.
struct FdGuard {
  int fd;
  ~FdGuard() {
    if (fd >= 0) close(fd);
  }
  int Release() {
    const int f = fd;
    fd = -1;
    return f;
  }
};

bool LoadRange(libevdev* dev, int code, GamepadMapper* mapper) {
  const input_absinfo* info = libevdev_get_abs_info(dev, static_cast<unsigned>(code));
  if (info == nullptr) return false;
  mapper->SetAxisRange(code, info->minimum, info->maximum);
  return true;
}

}  // namespace

std::unique_ptr<GamepadDevice> GamepadDevice::Open(const std::string& path,
                                                   const GamepadMapping& mapping,
                                                   GamepadMapper* mapper, std::string* error) {
  FdGuard guard{open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (guard.fd < 0) {
    *error = path + ": " + std::strerror(errno);
    return nullptr;
  }
  libevdev* dev = nullptr;
  const int rc = libevdev_new_from_fd(guard.fd, &dev);
  if (rc < 0) {
    *error = path + ": not an input device (" + std::strerror(-rc) + ")";
    return nullptr;
  }
  const std::string name = libevdev_get_name(dev) != nullptr ? libevdev_get_name(dev) : "";
  mapper->Reset();
  if (!LoadRange(dev, mapping.linear.code, mapper) ||
      !LoadRange(dev, mapping.angular.code, mapper) ||
      !libevdev_has_event_code(dev, EV_KEY, static_cast<unsigned>(mapping.deadman_button))) {
    *error = path + " ('" + name + "') lacks the configured axes or deadman button";
    libevdev_free(dev);
    return nullptr;
  }
  std::unique_ptr<GamepadDevice> device(new GamepadDevice(guard.Release(), dev, name));
  for (const auto& [code, action] : mapping.buttons) {
    if (libevdev_has_event_code(dev, EV_KEY, static_cast<unsigned>(code))) continue;
    const char* button = libevdev_event_code_get_name(EV_KEY, static_cast<unsigned>(code));
    device->missing_ += (device->missing_.empty() ? "" : ", ") + std::string(ActionName(action)) +
                        " (" + (button != nullptr ? button : "?") + ")";
  }
  return device;
}

GamepadDevice::~GamepadDevice() {
  libevdev_free(dev_);
  close(fd_);
}

bool GamepadDevice::Drain(GamepadMapper* mapper) {
  unsigned flag = LIBEVDEV_READ_FLAG_NORMAL;
  for (;;) {
    input_event ev{};
    const int rc = libevdev_next_event(dev_, flag, &ev);
    if (rc == LIBEVDEV_READ_STATUS_SYNC) {
      // Events were dropped: the mapper releases the deadman, libevdev replays the state.
      if (flag == LIBEVDEV_READ_FLAG_NORMAL) mapper->OnEvent(EV_SYN, SYN_DROPPED, 0);
      flag = LIBEVDEV_READ_FLAG_SYNC;
      mapper->OnEvent(ev.type, ev.code, ev.value);
    } else if (rc == LIBEVDEV_READ_STATUS_SUCCESS) {
      mapper->OnEvent(ev.type, ev.code, ev.value);
    } else if (rc == -EAGAIN) {
      if (flag == LIBEVDEV_READ_FLAG_SYNC) {
        flag = LIBEVDEV_READ_FLAG_NORMAL;
        continue;
      }
      return true;
    } else {
      return false;  // -ENODEV after an unplug, or another read error
    }
  }
}

}  // namespace occ::teleop
