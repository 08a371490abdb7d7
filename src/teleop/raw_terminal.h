// RAII raw mode for a terminal: no echo, no line buffering, no signals from keys
// (Ctrl-C arrives as byte 3); the saved mode is restored by the destructor.
#pragma once

#include <termios.h>

namespace occ::teleop {

class RawTerminal {
 public:
  // Does nothing (ok() false) if `fd` is not a terminal.
  explicit RawTerminal(int fd);
  ~RawTerminal();
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;
  bool ok() const { return ok_; }

 private:
  int fd_;
  bool ok_ = false;
  termios saved_{};
};

}  // namespace occ::teleop
