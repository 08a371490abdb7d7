#include "can_emulator/plant_factory.h"

#include <stdexcept>

namespace occ::can_emulator {

std::unique_ptr<MotorPlant> MakePlant(const std::string& name, const std::string& robot_file,
                                      const std::string& track_file, double dt_s) {
  (void)robot_file;
  (void)track_file;
  (void)dt_s;
  if (name == "first-order") return std::make_unique<FirstOrderPlant>();
  throw std::runtime_error("plant '" + name + "' is not available (first-order)");
}

}  // namespace occ::can_emulator
