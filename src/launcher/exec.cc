#include "launcher/exec.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace occ::launch {

void ExecChild(const std::vector<std::string>& argv, const std::string& lcm_url) {
  setenv("LCM_DEFAULT_URL", lcm_url.c_str(), 1);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  execvp(args[0], args.data());
  std::fprintf(stderr, "cannot exec %s: %s\n", args[0], std::strerror(errno));
  _exit(127);
}

}  // namespace occ::launch
