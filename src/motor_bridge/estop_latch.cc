#include "motor_bridge/estop_latch.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace occ::motor_bridge {

void SaveEstopLatch(const std::string& path, const std::vector<std::string>& holders) {
  if (holders.empty()) {
    if (std::remove(path.c_str()) != 0 && std::ifstream(path).good()) {
      throw std::runtime_error("cannot remove the e-stop latch " + path);
    }
    return;
  }
  const std::string tmp = path + ".tmp";
  std::error_code ec;
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  if (!folder.empty()) std::filesystem::create_directories(folder, ec);
  {
    std::ofstream out(tmp);
    for (const std::string& h : holders) out << h << "\n";
    out.flush();
    if (!out) throw std::runtime_error("cannot write the e-stop latch " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    throw std::runtime_error("cannot write the e-stop latch " + path);
  }
}

std::vector<std::string> LoadEstopLatch(const std::string& path) {
  std::vector<std::string> holders;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) holders.push_back(line);
  }
  return holders;
}

}  // namespace occ::motor_bridge
