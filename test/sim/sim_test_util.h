// Shared helpers of the simulator tests: the shipped robot, tracks from text, and
// averages of short open-loop runs.
#pragma once

#include <array>
#include <string>

#include "common/robot_config.h"
#include "sim/physics/run.h"
#include "sim/physics/simulator.h"
#include "sim/physics/track.h"

namespace occ::sim::testing {

inline RobotConfig ShippedRobot() { return LoadRobotConfig("config/robot.yaml"); }

// A flat plate at the given ground rotation, the robot starting 200 mm before its middle.
inline Track FlatTrack(double slope_deg) {
  return ParseTrack("spec: flat\nslope_deg: " + std::to_string(slope_deg) +
                        "\nstart_s_m: -0.2\nend_s_m: 0.2\ndrive_speed_m_s: 0.01\n",
                    "flat.yaml");
}

struct Averages {
  std::array<double, kNumWheels> reported_nm{};  // from the published currents (§8)
  std::array<double, kNumWheels> reported_sd_nm{};
  std::array<double, kNumWheels> spring_nm{};  // ground truth
};

// Equal set speeds; averages over [settle_s, settle_s + average_s).
inline Averages RunEqual(Simulator* sim, double speed_m_s, double settle_s, double average_s) {
  Averages a;
  const RobotConfig& robot = sim->robot();
  std::array<double, kNumWheels> sum2{};
  int n = 0;
  while (sim->time_s() < settle_s + average_s) {
    const SensorReadings& s = sim->Step(EqualTargets(robot, speed_m_s));
    if (sim->time_s() <= settle_s) continue;
    const Truth t = sim->truth();
    for (int i = 0; i < kNumWheels; ++i) {
      const double tau = WheelTorqueFromCurrent(robot, i, s.current_a[i]);
      a.reported_nm[i] += tau;
      sum2[i] += tau * tau;
      a.spring_nm[i] += t.spring_torque_nm[i];
    }
    ++n;
  }
  for (int i = 0; i < kNumWheels; ++i) {
    a.reported_nm[i] /= n;
    a.spring_nm[i] /= n;
    a.reported_sd_nm[i] =
        std::sqrt(std::max(0.0, sum2[i] / n - a.reported_nm[i] * a.reported_nm[i]));
  }
  return a;
}

}  // namespace occ::sim::testing
