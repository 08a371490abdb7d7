#include "can_emulator/plant.h"

#include <cmath>

namespace occ::can_emulator {

void FirstOrderPlant::Step(const std::array<double, 4>& target_rad_s,
                           const std::array<bool, 4>& powered, double dt_s) {
  for (int i = 0; i < 4; ++i) {
    MotorReading& m = m_[i];
    const double tau = powered[i] ? p_.time_constant_s : p_.coast_time_constant_s;
    const double goal = powered[i] ? target_rad_s[i] : 0.0;
    const double alpha = 1.0 - std::exp(-dt_s / tau);
    const double dw = (goal - m.velocity_rad_s) * alpha;
    m.velocity_rad_s += dw;
    m.position_rad += m.velocity_rad_s * dt_s;
    m.current_a = powered[i] ? p_.inertia_kg_m2 * dw / dt_s / p_.torque_constant_nm_a : 0.0;
    m.voltage_v = powered[i]
                      ? p_.resistance_ohm * m.current_a + p_.torque_constant_nm_a * m.velocity_rad_s
                      : 0.0;
  }
}

}  // namespace occ::can_emulator
