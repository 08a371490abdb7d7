#include "feedback/feedback_lcm.h"

namespace occ::feedback {

occ::feedback_status_t ToLcm(const Status& status, const WheelSetpoints& tick, Mode mode) {
  occ::feedback_status_t msg{};
  msg.utime = tick.utime;
  msg.seq = tick.seq;
  msg.mode = mode == Mode::kThesis ? "thesis" : "default";
  msg.active = status.active;
  msg.leader = static_cast<int8_t>(status.leader);
  msg.torque_diff_nm = status.torque_diff_nm;
  msg.correction_m_s = status.correction_m_s;
  return msg;
}

}  // namespace occ::feedback
