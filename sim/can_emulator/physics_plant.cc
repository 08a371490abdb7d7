#include "can_emulator/physics_plant.h"

#include "common/robot_config.h"
#include "sim/physics/simulator.h"
#include "sim/physics/track.h"

namespace occ::can_emulator {

namespace {

// A plate long enough for the test runs: at 150 rad/s motor speed the rim moves
// 17 mm/s, so 0.5 m lasts half a minute.
constexpr const char* kFlatTrack =
    "spec: flat\n"
    "slope_deg: 0.0\n"
    "start_s_m: -0.25\n"
    "end_s_m: 0.25\n"
    "drive_speed_m_s: 0.011\n";

}  // namespace

PhysicsPlant::PhysicsPlant(const std::string& robot_file, const std::string& track_file,
                           double dt_s) {
  const RobotConfig robot = LoadRobotConfig(robot_file);
  const sim::Track track =
      track_file.empty() ? sim::ParseTrack(kFlatTrack, "<flat plate>") : sim::LoadTrack(track_file);
  sim::SimOptions options;
  options.tick_s = dt_s;
  sim_ = std::make_unique<sim::Simulator>(robot, track, options);
}

PhysicsPlant::~PhysicsPlant() = default;

void PhysicsPlant::Step(const std::array<double, 4>& target_rad_s,
                        const std::array<bool, 4>& powered, double dt_s) {
  (void)dt_s;  // fixed at construction
  std::array<double, kNumWheels> t{};
  for (int i = 0; i < 4; ++i) t[i] = powered[i] ? target_rad_s[i] : 0.0;
  sim_->Step(t, true);
}

MotorReading PhysicsPlant::Read(int motor) const {
  const sim::SensorReadings& s = sim_->sensors();
  MotorReading m;
  m.position_rad = s.position_rad[motor];
  m.velocity_rad_s = s.velocity_rad_s[motor];
  m.current_a = s.current_a[motor];
  m.voltage_v = s.voltage_v[motor];
  return m;
}

}  // namespace occ::can_emulator
