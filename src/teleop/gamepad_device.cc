#include "teleop/gamepad_device.h"

#include <fcntl.h>
#include <libevdev/libevdev.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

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

// Why `dev` cannot serve `mapping` ("" if it can; missing action buttons are not a reason).
std::string Lacks(libevdev* dev, const GamepadMapping& mapping) {
  std::string lacks;
  auto need = [&](unsigned type, int code) {
    if (libevdev_has_event_code(dev, type, static_cast<unsigned>(code))) return;
    const char* n = libevdev_event_code_get_name(type, static_cast<unsigned>(code));
    lacks += (lacks.empty() ? "lacks " : ", ") + std::string(n != nullptr ? n : "?");
  };
  need(EV_ABS, mapping.linear.code);
  need(EV_ABS, mapping.angular.code);
  need(EV_KEY, mapping.deadman_button);
  return lacks;
}

int EventNumber(const std::string& node) {
  const size_t at = node.rfind("event");
  return at == std::string::npos ? -1 : std::atoi(node.c_str() + at + 5);
}

}  // namespace

std::vector<InputDeviceInfo> ListInputDevices(const GamepadMapping& mapping,
                                              const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<InputDeviceInfo> out;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string file = e.path().filename().string();
    if (file.rfind("event", 0) != 0) continue;
    InputDeviceInfo info;
    info.node = e.path().string();
    FdGuard fd{open(info.node.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
    libevdev* dev = nullptr;
    if (fd.fd < 0) {
      info.problem =
          errno == EACCES ? "no permission (group input, or the udev rule)" : std::strerror(errno);
    } else if (const int rc = libevdev_new_from_fd(fd.fd, &dev); rc < 0) {
      info.problem = std::string("not an input device (") + std::strerror(-rc) + ")";
    } else {
      info.name = libevdev_get_name(dev) != nullptr ? libevdev_get_name(dev) : "";
      info.problem = Lacks(dev, mapping);
      libevdev_free(dev);
    }
    for (const fs::directory_entry& l : fs::directory_iterator(dir + "/by-id", ec)) {
      if (fs::equivalent(l.path(), e.path(), ec)) info.by_id.push_back(l.path().string());
    }
    out.push_back(info);
  }
  std::sort(out.begin(), out.end(), [](const InputDeviceInfo& a, const InputDeviceInfo& b) {
    return EventNumber(a.node) < EventNumber(b.node);
  });
  return out;
}

std::string ResolveDevice(const std::string& device, const GamepadMapping& mapping,
                          std::string* error, const std::string& dir) {
  if (device.rfind("name:", 0) != 0) return device;
  const std::string text = device.substr(5);
  std::string seen;
  for (const InputDeviceInfo& d : ListInputDevices(mapping, dir)) {
    if (!d.name.empty()) seen += (seen.empty() ? "" : ", ") + ("'" + d.name + "'");
    if (d.problem.empty() && d.name.find(text) != std::string::npos) return d.node;
  }
  *error = "no usable input device named like '" + text + "' under " + dir +
           (seen.empty() ? " (none readable)" : " (seen: " + seen + ")");
  return "";
}

std::unique_ptr<GamepadDevice> GamepadDevice::Open(const std::string& device,
                                                   const GamepadMapping& mapping,
                                                   GamepadMapper* mapper, std::string* error) {
  const std::string path = ResolveDevice(device, mapping, error);
  if (path.empty()) return nullptr;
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
  const std::string lacks = Lacks(dev, mapping);
  if (!lacks.empty() || !LoadRange(dev, mapping.linear.code, mapper) ||
      !LoadRange(dev, mapping.angular.code, mapper)) {
    *error = path + " ('" + name + "') " + (lacks.empty() ? "lacks an axis range" : lacks) +
             " of the configured mapping";
    libevdev_free(dev);
    return nullptr;
  }
  std::unique_ptr<GamepadDevice> pad(new GamepadDevice(guard.Release(), dev, name));
  for (const auto& [code, action] : mapping.buttons) {
    if (libevdev_has_event_code(dev, EV_KEY, static_cast<unsigned>(code))) continue;
    const char* button = libevdev_event_code_get_name(EV_KEY, static_cast<unsigned>(code));
    pad->missing_ += (pad->missing_.empty() ? "" : ", ") + std::string(ActionName(action)) + " (" +
                     (button != nullptr ? button : "?") + ")";
  }
  return pad;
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
