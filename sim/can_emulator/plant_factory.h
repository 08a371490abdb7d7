// Builds the emulator's plant by name: "first-order" (always there) or "physics" (the
// simulator in sim/physics, when it is part of the build). Throws on an unknown name.
#pragma once

#include <memory>
#include <string>

#include "can_emulator/plant.h"

namespace occ::can_emulator {

std::unique_ptr<MotorPlant> MakePlant(const std::string& name, const std::string& robot_file,
                                      const std::string& track_file, double dt_s);
// True if the simulator physics is part of this build.
bool HavePhysicsPlant();

}  // namespace occ::can_emulator
