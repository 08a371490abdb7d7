// A gamepad opened with libevdev (RAII: the descriptor and the libevdev handle are owned
// from the first line). Events go to a GamepadMapper; a vanished device (hot-unplug) is
// reported, never thrown.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "teleop/gamepad_mapper.h"

struct libevdev;

namespace occ::teleop {

// One /dev/input/event* node as --list-devices shows it.
struct InputDeviceInfo {
  std::string node;                // /dev/input/eventN
  std::vector<std::string> by_id;  // its /dev/input/by-id/... links
  std::string name;                // the kernel's device name ("" if it cannot be opened)
  std::string problem;             // "" = usable with the mapping; else why not
};

// The event nodes under `dir` (/dev/input), each checked against `mapping` (the axes,
// the deadman and the action buttons). Sorted by node number.
std::vector<InputDeviceInfo> ListInputDevices(const GamepadMapping& mapping,
                                              const std::string& dir = "/dev/input");
// The configured device to a node: a path (/dev/input/eventN, /dev/input/by-id/...) as it
// is, or "name:TEXT": the first usable event node whose name contains TEXT. Returns "" with
// `error` set when no device matches.
std::string ResolveDevice(const std::string& device, const GamepadMapping& mapping,
                          std::string* error, const std::string& dir = "/dev/input");

class GamepadDevice {
 public:
  // Opens `device` (a path or "name:TEXT", ResolveDevice) non-blocking and loads the mapped
  // axes' ranges into `mapper`. Returns nullptr with `error` set if it cannot be opened or
  // lacks the mapped axes or deadman.
  static std::unique_ptr<GamepadDevice> Open(const std::string& device,
                                             const GamepadMapping& mapping, GamepadMapper* mapper,
                                             std::string* error);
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
