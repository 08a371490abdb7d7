#include "motor_bridge/motor_bridge_lcm.h"

namespace occ::motor_bridge {

occ::motor_state_t ToLcm(const MotorState& s) {
  occ::motor_state_t m;
  m.utime = s.utime;
  m.seq = s.seq;
  for (int i = 0; i < 4; ++i) {
    m.position_rad[i] = s.position_rad[i];
    m.velocity_rad_s[i] = s.velocity_rad_s[i];
    m.current_a[i] = s.current_a[i];
    m.voltage_v[i] = s.voltage_v[i];
    m.status[i] = s.status[i];
  }
  return m;
}

occ::can_status_t ToLcm(const CanStatus& s, const std::string& interface, int64_t utime) {
  occ::can_status_t m;
  m.utime = utime;
  m.interface = interface;
  m.bus_state = canopen::ToString(s.bus.state);
  m.tx_error_count = s.bus.tx_errors;
  m.rx_error_count = s.bus.rx_errors;
  m.error_frames = s.error_frames;
  m.bus_off_count = s.bus_off_count;
  m.tx_dropped = s.tx_dropped;
  m.tx_errors = s.tx_errors;
  m.bus_load_percent = s.bus_load.nominal_percent;
  m.bus_load_worst_percent = s.bus_load.worst_percent;
  for (int i = 0; i < 4; ++i) {
    const DriveReport& d = s.drives[i];
    m.statusword[i] = static_cast<int16_t>(d.statusword);
    m.heartbeat_ok[i] = d.heartbeat_ok;
    m.emcy_code[i] = d.emcy_code;
    m.drive_phase[i] = ToString(d.phase);
    m.emcy_count[i] = static_cast<int32_t>(d.emcy_count);
    m.fault_resets[i] = static_cast<int32_t>(d.fault_resets);
    m.heartbeat_losses[i] = static_cast<int32_t>(d.heartbeat_losses);
    m.restarts[i] = static_cast<int32_t>(d.restarts);
  }
  return m;
}

}  // namespace occ::motor_bridge
