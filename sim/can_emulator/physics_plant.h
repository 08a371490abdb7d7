// The simulator's physics (sim/physics) as the emulated drives' plant: the four motors,
// their PI speed controllers, drivetrain and robot on a track, so the real bridge can
// run in the loop of the whole simulated robot.
#pragma once

#include <memory>
#include <string>

#include "can_emulator/plant.h"

namespace occ::sim {
class Simulator;
}

namespace occ::can_emulator {

class PhysicsPlant : public MotorPlant {
 public:
  // `track_file` empty: a flat plate. Steps of exactly `dt_s` (the simulator's tick).
  PhysicsPlant(const std::string& robot_file, const std::string& track_file, double dt_s);
  ~PhysicsPlant() override;
  // A drive that is not powered gets target 0 from its (simulated) speed controller:
  // the simulator has one enable for all four drives, so it holds rather than coasts.
  void Step(const std::array<double, 4>& target_rad_s, const std::array<bool, 4>& powered,
            double dt_s) override;
  MotorReading Read(int motor) const override;

 private:
  std::unique_ptr<sim::Simulator> sim_;
};

}  // namespace occ::can_emulator
