// What the emulated drives' motors are attached to: four motors with their own speed
// controllers, stepped with explicit time. FirstOrderPlant is the trivial plant for
// frame-level tests; the simulator physics implements the same interface for the
// closed-loop runs (physics_plant.h).
#pragma once

#include <array>

namespace occ::can_emulator {

struct MotorReading {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
  double current_a = 0.0;
  double voltage_v = 0.0;
};

class MotorPlant {
 public:
  virtual ~MotorPlant() = default;
  // Advances by dt_s. A motor whose `powered` is false gets no voltage (coasts).
  virtual void Step(const std::array<double, 4>& target_rad_s, const std::array<bool, 4>& powered,
                    double dt_s) = 0;
  virtual MotorReading Read(int motor) const = 0;
};

// Speed follows the target with a first-order lag while powered, and decays with a
// slower coast constant while not. Current and voltage follow a DC motor model
// (i = J dw/dt / k_t, u = R i + k_e w) so they are plausible, not physics.
class FirstOrderPlant : public MotorPlant {
 public:
  struct Params {
    double time_constant_s = 0.005;
    double coast_time_constant_s = 0.05;
    double torque_constant_nm_a = 0.0134;
    double resistance_ohm = 4.1;
    double inertia_kg_m2 = 1.0e-5;  // rotor plus reflected load
  };
  FirstOrderPlant() = default;
  explicit FirstOrderPlant(const Params& p) : p_(p) {}
  void Step(const std::array<double, 4>& target_rad_s, const std::array<bool, 4>& powered,
            double dt_s) override;
  MotorReading Read(int motor) const override { return m_[motor]; }

 private:
  Params p_;
  std::array<MotorReading, 4> m_{};
};

}  // namespace occ::can_emulator
