#include "sim/node/sim_lcm.h"

namespace occ::sim {

occ::motor_state_t ToLcm(const SensorReadings& r) {
  occ::motor_state_t m;
  m.utime = r.utime_us;
  m.seq = r.seq;
  for (int i = 0; i < kNumWheels; ++i) {
    m.position_rad[i] = r.position_rad[i];
    m.velocity_rad_s[i] = r.velocity_rad_s[i];
    m.current_a[i] = r.current_a[i];
    m.voltage_v[i] = r.voltage_v[i];
    m.status[i] = r.status[i];
  }
  return m;
}

occ::sim_truth_t ToLcm(const Truth& t, const EnergyBalance& e, int64_t utime_us, int64_t seq) {
  occ::sim_truth_t m;
  m.utime = utime_us;
  m.seq = seq;
  m.x_m = t.x_m;
  m.y_m = t.y_m;
  m.pitch_rad = t.pitch_rad;
  m.s_front_m = t.s_front_m;
  m.s_rear_m = t.s_rear_m;
  m.speed_m_s = t.speed_m_s;
  m.path_length_m = t.path_length_m;
  for (int i = 0; i < kNumWheels; ++i) {
    m.wheel_path_m[i] = t.wheel_path_m[i];
    m.wheel_angle_rad[i] = t.wheel_angle_rad[i];
    m.wheel_slip[i] = t.wheel_slip[i];
    m.spring_torque_nm[i] = t.spring_torque_nm[i];
    m.normal_force_n[i] = t.normal_force_n[i];
    m.traction_force_n[i] = t.traction_force_n[i];
    m.motor_current_a[i] = t.motor_current_a[i];
  }
  m.yaw_rad = t.yaw_rad;
  m.yaw_rate_rad_s = t.yaw_rate_rad_s;
  m.plane_x_m = t.plane_x_m;
  m.plane_y_m = t.plane_y_m;
  m.energy_in_j = e.in_j;
  m.energy_loss_j = e.loss_j();
  m.energy_stored_j = e.stored_j;
  m.detached = t.detached;
  return m;
}

}  // namespace occ::sim
