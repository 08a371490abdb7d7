#include "launcher/isolation.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

namespace occ::launch {

bool InPrivateNetwork() {
  // /proc/self/net/dev lists the interfaces of this process's network namespace
  // (/sys/class/net would show the namespace sysfs was mounted in).
  std::ifstream in("/proc/self/net/dev");
  if (!in) return false;
  std::string line;
  int interfaces = 0;
  bool only_lo = true;
  while (std::getline(in, line)) {
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;  // the two header lines
    std::string name = line.substr(0, colon);
    name.erase(0, name.find_first_not_of(' '));
    ++interfaces;
    if (name != "lo") only_lo = false;
  }
  return interfaces > 0 && only_lo;
}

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
