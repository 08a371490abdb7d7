// The operator's e-stop as the drives' owner keeps it (the motor bridge, the simulator
// node): a set of holders. Any engage takes effect; each source that engaged it must
// release it itself, so a reconnecting gamepad, a second operator or a restarted node
// cannot lift another's. Pure.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

namespace occ {

class Estop {
 public:
  // `engaged` = stop, false = release. Returns false (and changes nothing, counted in
  // refused()) for a release from a source that holds none. Source names are cut to 64
  // printable characters (others, and ',', become '?'); "" becomes "?".
  bool On(const std::string& source, bool engaged);
  bool engaged() const { return !holders_.empty(); }
  // The holders in order, comma-separated ("" when released).
  std::string holders() const;
  std::vector<std::string> holder_list() const { return {holders_.begin(), holders_.end()}; }
  int64_t refused() const { return refused_; }

 private:
  std::set<std::string> holders_;
  int64_t refused_ = 0;
};

// An operator's estop_t applied to `estop` and logged, the same in every node that owns
// drives (`node`: its name for the log). Returns true if the set of holders changed: only
// then has a latch file something new to keep.
bool ApplyEstop(Estop& estop, const std::string& source, bool engaged, const std::string& reason,
                const std::string& node);

}  // namespace occ
