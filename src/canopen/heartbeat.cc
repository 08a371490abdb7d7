#include "canopen/heartbeat.h"

namespace occ::canopen {

std::optional<CanFrame> HeartbeatProducer::Poll(int64_t now_us, NmtState state) {
  if (period_us_ <= 0 || now_us - last_us_ < period_us_) return std::nullopt;
  // Keep the phase unless we fell more than a period behind.
  last_us_ = now_us - last_us_ < 2 * period_us_ ? last_us_ + period_us_ : now_us;
  return MakeHeartbeat(node_, state);
}

void HeartbeatConsumer::OnHeartbeat(int64_t now_us, NmtState state) {
  seen_ = true;
  last_us_ = now_us;
  state_ = state;
}

}  // namespace occ::canopen
