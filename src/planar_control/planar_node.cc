#include "planar_control/planar_node.h"

#include <spdlog/spdlog.h>

#include "planar_control/planar_lcm.h"

namespace occ::planar {

PlanarNode::PlanarNode(lcm::LCM& lcm, const PlanarConfig& config) : lcm_(lcm), controller_(config) {
  // Ready once configured and subscribed: the tick source (simulator, bridge) may wait
  // for every node's readiness before it starts ticking.
  counters_.ready = true;
  counters_.state = "waiting for ticks";
  Subscribe<occ::teleop_t>(lcm_, channel::kTeleop, kControlQueue,
                           [this](const occ::teleop_t& m) { OnTeleop(m); });
  Subscribe<occ::wheel_state_t>(lcm_, channel::kWheelState, kControlQueue,
                                [this](const occ::wheel_state_t& m) { OnWheelState(m); });
}

void PlanarNode::OnTeleop(const occ::teleop_t& msg) {
  ++counters_.received;
  if (controller_.SetCommand(FromLcm(msg), last_tick_utime_)) return;
  ++counters_.rejected;
  int64_t suppressed = 0;
  if (reject_log_.Allow(&suppressed)) {
    spdlog::warn(
        "planar_control: rejected teleop from '{}' (v={} m/s, omega={} rad/s): "
        "non-finite or beyond max_linear_speed_m_s={} / max_angular_speed_rad_s={}"
        " ({} more suppressed)",
        msg.source, msg.linear_speed_m_s, msg.angular_speed_rad_s,
        controller_.config().max_linear_speed_m_s, controller_.config().max_angular_speed_rad_s,
        suppressed);
  }
}

void PlanarNode::OnWheelState(const occ::wheel_state_t& msg) {
  const int64_t t0 = MonotonicUs();
  ++counters_.received;
  if (last_tick_utime_ >= 0 && msg.utime <= last_tick_utime_) {
    ++counters_.rejected;  // out of order or repeated tick
    return;
  }
  const double dt_s = last_tick_utime_ < 0 ? 0.0 : 1e-6 * (msg.utime - last_tick_utime_);
  last_tick_utime_ = msg.utime;
  const PlanarOutput out = controller_.Step(msg.utime, dt_s);
  const occ::wheel_speeds_t plan = ToLcm(out, msg.seq, msg.utime);
  lcm_.publish(channel::kWheelPlan, &plan);
  if (out.state == CommandState::kStale) ++counters_.stale;
  LogState(out.state);
  counters_.state = ToString(out.state);
  counters_.last_seq = msg.seq;
  counters_.RecordStep(static_cast<double>(MonotonicUs() - t0));
}

void PlanarNode::LogState(CommandState state) {
  if (state == CommandState::kStale) {
    int64_t suppressed = 0;
    if (stale_log_.Allow(&suppressed)) {
      spdlog::warn("planar_control: teleop command older than {} s: ramping to zero",
                   controller_.config().teleop_timeout_s);
    }
  } else if (state != last_state_) {
    spdlog::info("planar_control: {} -> {}", ToString(last_state_), ToString(state));
  }
  last_state_ = state;
}

}  // namespace occ::planar
