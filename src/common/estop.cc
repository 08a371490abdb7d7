#include "common/estop.h"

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

}  // namespace occ
