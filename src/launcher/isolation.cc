#include "launcher/isolation.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

namespace occ::launch {

std::string ReexecIsolated(const std::vector<std::string>& argv) {
  const bool root = geteuid() == 0;
  std::vector<std::string> args = {"unshare",
                                   root ? "-n" : "-rn",
                                   "--",
                                   "sh",
                                   "-c",
                                   "ip link set lo up && ip link set lo multicast on && "
                                   "ip route add 224.0.0.0/4 dev lo && exec \"$@\"",
                                   "occ-netns"};
  args.insert(args.end(), argv.begin(), argv.end());
  std::vector<char*> c_args;
  for (auto& a : args) c_args.push_back(a.data());
  c_args.push_back(nullptr);
  setenv("OCC_ISOLATED", "1", 1);
  execvp("unshare", c_args.data());
  return std::string("cannot exec unshare: ") + std::strerror(errno);
}

}  // namespace occ::launch
