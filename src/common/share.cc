#include "common/share.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace fs = std::filesystem;

namespace occ {

std::string InstalledShareDir() {
  if (const char* env = std::getenv("OCC_SHARE"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  if (ec) return "";
  const fs::path share = exe.parent_path().parent_path() / "share" / "occ";
  return fs::is_directory(share / "config", ec) ? share.string() : "";
}

std::string ResolveShared(const std::string& relative) {
  std::error_code ec;
  if (relative.empty() || fs::path(relative).is_absolute() || fs::exists(relative, ec)) {
    return relative;
  }
  const std::string share = InstalledShareDir();
  if (share.empty()) return relative;
  const fs::path installed = fs::path(share) / relative;
  return fs::exists(installed, ec) ? installed.string() : relative;
}

}  // namespace occ
