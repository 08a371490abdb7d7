#include "can_emulator/plant_factory.h"

#include <stdexcept>

#ifdef OCC_HAVE_SIM_PHYSICS
#include "can_emulator/physics_plant.h"
#endif

namespace occ::can_emulator {

std::unique_ptr<MotorPlant> MakePlant(const std::string& name, const std::string& robot_file,
                                      const std::string& track_file, double dt_s) {
  if (name == "first-order") return std::make_unique<FirstOrderPlant>();
#ifdef OCC_HAVE_SIM_PHYSICS
  if (name == "physics") return std::make_unique<PhysicsPlant>(robot_file, track_file, dt_s);
#else
  (void)robot_file;
  (void)track_file;
  (void)dt_s;
#endif
  throw std::runtime_error("plant '" + name + "' is not available in this build");
}

bool HavePhysicsPlant() {
#ifdef OCC_HAVE_SIM_PHYSICS
  return true;
#else
  return false;
#endif
}

}  // namespace occ::can_emulator
