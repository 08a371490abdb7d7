// Helpers shared by the feedforward controller's tests: the configuration, announcements,
// plans, and a scripted robot whose encoders move exactly as the rigid-body kinematics say
// (generated from the configuration table).
#pragma once

#include <array>
#include <string>
#include <utility>

#include "feedforward/feedforward_controller.h"
#include "kinematics/configuration.h"

namespace occ::ff {

inline constexpr double kR = 0.030, kA = 0.050, kPi = 3.14159265358979323846;
inline constexpr double kDt = 0.002;  // 500 Hz ticks
inline constexpr double kV = 0.010;   // 10 mm/s, the thesis' speed
inline constexpr int kFL = 0, kFR = 1, kRR = 2, kRL = 3;

inline FeedforwardConfig Config(Mode mode = Mode::kExact, double smoothing_s = 0.0) {
  FeedforwardConfig c;
  c.mode = mode;
  c.wheel_radius_m = kR;
  c.wheel_distance_m = kA;
  c.smoothing_s = smoothing_s;
  return c;
}

inline Obstacle Announcement(const std::string& kind, double gamma_deg, double size_m,
                             double distance_m, int direction = 1) {
  Obstacle o;
  o.source = "test";
  o.kind = kind;
  o.gamma_deg = gamma_deg;
  o.size_m = size_m;
  o.distance_m = distance_m;
  o.direction = direction;
  return o;
}

// The robot: kinematic front centre at s, encoders at the table's motor angles (plus
// arbitrary per-wheel zero offsets), physical angle = direction * kinematic angle.
struct ScriptedRobot {
  kin::ConfigurationTable table;
  int direction = 1;
  std::array<double, 4> zero{0.3, -1.1, 2.5, 0.7};
  double rear_windup_m = 0.0;  // extra follower rotation (times r), for cam tests

  ScriptedRobot(const std::string& spec, int dir)
      : table(kin::ConfigurationTable::Build(kin::OffsetPath(kin::ProfileFromSpec(spec), kR), kA,
                                             1e-4)),
        direction(dir) {}

  WheelState At(double s) const {
    const kin::Configuration c = table.At(s);
    const double kin_front = c.motor_front_rad, kin_rear = c.motor_rear_rad + rear_windup_m / kR;
    WheelState w;
    const bool fwd = direction > 0;
    w.angle_rad[kFL] = direction * (fwd ? kin_front : kin_rear) + zero[kFL];
    w.angle_rad[kFR] = direction * (fwd ? kin_front : kin_rear) + zero[kFR];
    w.angle_rad[kRR] = direction * (fwd ? kin_rear : kin_front) + zero[kRR];
    w.angle_rad[kRL] = direction * (fwd ? kin_rear : kin_front) + zero[kRL];
    w.valid = {true, true, true, true};
    return w;
  }
};

inline WheelSetpoints Plan(double v) {
  WheelSetpoints p;
  p.speed_m_s = {v, v, v, v};
  p.enable = true;
  return p;
}

// Kinematic front / rear speed of the left side from an output.
inline std::pair<double, double> KinematicLeft(const Output& out, int direction) {
  const auto& s = out.speeds.speed_m_s;
  return direction > 0 ? std::make_pair(s[kFL], s[kRL]) : std::make_pair(-s[kRL], -s[kFL]);
}

}  // namespace occ::ff
