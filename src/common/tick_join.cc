#include "common/tick_join.h"

namespace occ {

const char* ToString(Missing why) {
  switch (why) {
    case Missing::kTimedOut:
      return "its wait timed out";
    case Missing::kSuperseded:
      return "a newer tick came first";
    case Missing::kNewEpoch:
      return "the tick source restarted";
  }
  return "?";
}

}  // namespace occ
