// A gamepad opened with libevdev (RAII: the descriptor and the libevdev handle are owned
// from the first line). Events go to a GamepadMapper; a vanished device (hot-unplug) is
// reported, never thrown.
#pragma once

#include <memory>
#include <string>

#include "teleop/gamepad_mapper.h"

struct libevdev;

namespace occ::teleop {

class GamepadDevice {
 public:
  // Opens `path` non-blocking and loads the mapped axes' ranges into `mapper`.
  // Returns nullptr with `error` set if it cannot be opened or lacks the mapped axes.
  static std::unique_ptr<GamepadDevice> Open(const std::string& path, const GamepadMapping& mapping,
                                             GamepadMapper* mapper, std::string* error);
  ~GamepadDevice();
  GamepadDevice(const GamepadDevice&) = delete;
  GamepadDevice& operator=(const GamepadDevice&) = delete;

  int fd() const { return fd_; }
  const std::string& name() const { return name_; }
  // Configured action buttons the device does not have ("" if none), e.g. "estop (BTN_START)".
  const std::string& missing_buttons() const { return missing_; }
  // Feeds every pending event to `mapper`. Returns false if the device is gone.
  bool Drain(GamepadMapper* mapper);

 private:
  GamepadDevice(int fd, libevdev* dev, std::string name) : fd_(fd), dev_(dev), name_(name) {}
  int fd_;
  libevdev* dev_;
  std::string name_;
  std::string missing_;
};

}  // namespace occ::teleop
