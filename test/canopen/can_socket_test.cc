// CanSocket on a host without a usable CAN interface: construction fails with a
// system_error naming the step, and no descriptor leaks (RAII from the first line).
// Real traffic over vcan is tested inside the VM (test/qemu).
#include "canopen/can_socket.h"

#include <dirent.h>
#include <gtest/gtest.h>

#include <system_error>

namespace occ::canopen {
namespace {

int OpenFds() {
  int n = 0;
  DIR* d = opendir("/proc/self/fd");
  if (!d) return -1;
  while (readdir(d)) ++n;
  closedir(d);
  return n;
}

TEST(CanSocket, MissingInterfaceThrowsAndLeaksNoDescriptor) {
  const int before = OpenFds();
  for (int i = 0; i < 50; ++i) {
    CanSocketOptions o;
    o.interface = "occnosuchcan0";
    o.virtual_bus = true;
    try {
      CanSocket s(o);
      FAIL() << "opened a socket on a missing interface";
    } catch (const std::system_error& e) {
      // Either this kernel has no AF_CAN (socket fails) or the name is unknown.
      const std::string what = e.what();
      EXPECT_TRUE(what.find("socket(PF_CAN") != std::string::npos ||
                  what.find("if_nametoindex(occnosuchcan0)") != std::string::npos)
          << what;
    }
  }
  EXPECT_EQ(OpenFds(), before);
}

}  // namespace
}  // namespace occ::canopen
