#include "common/estop.h"

#include <spdlog/spdlog.h>

namespace occ {

bool Estop::On(const std::string& source, bool engaged) {
  // The name is a line of the bridge's latch file: printable and short.
  std::string who = source.substr(0, 64);
  for (char& c : who) c = (c < 0x20 || c > 0x7e || c == ',') ? '?' : c;
  if (who.empty()) who = "?";
  if (engaged) {
    holders_.insert(who);
    return true;
  }
  if (holders_.erase(who) == 0) {
    ++refused_;
    return false;
  }
  return true;
}

std::string Estop::holders() const {
  std::string out;
  for (const std::string& h : holders_) out += (out.empty() ? "" : ",") + h;
  return out;
}

bool ApplyEstop(Estop& estop, const std::string& source, bool engaged, const std::string& reason,
                const std::string& node) {
  const std::string before = estop.holders();
  if (!estop.On(source, engaged)) {
    spdlog::warn("{}: e-stop release from '{}' refused: held by '{}'", node, source, before);
    return false;
  }
  const bool changed = estop.holders() != before;
  if (changed || engaged) {
    spdlog::warn("{}: e-stop {} by '{}' ({}): held by '{}'", node, engaged ? "ENGAGED" : "released",
                 source, reason, estop.holders());
  }
  return changed;
}

}  // namespace occ
