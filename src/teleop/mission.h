// Mission files: timed segments of (v, omega) and obstacle announcements, for scripted,
// repeatable runs. Mission time starts at 0 with the first clock tick; the player is
// pure (give it the mission time), the node decides which clock drives it.
//
//   name: straight_turn_stop           # optional
//   description: free text             # optional
//   segments:                          # played in order
//     - linear_speed_m_s: 0.02         # default 0
//       angular_speed_rad_s: 0.0       # default 0, positive = turn left
//       linear_speed_end_m_s: 0.08     # optional: a ramp from linear_speed_m_s to this
//                                      # over the segment (needs duration_s)
//       deadman: true                  # default true; false = stop (deadman released)
//       duration_s: 15.0               # exactly one of duration_s, distance_m, angle_deg:
//     - {linear_speed_m_s: 0.02, distance_m: 0.3}       # duration = distance / |v|
//     - {angular_speed_rad_s: 0.2, angle_deg: 90}       # duration = angle / |omega|
//   obstacles:                         # optional, published on OCC_OBSTACLE at at_s
//     - {at_s: 1.0, kind: concave, gamma_deg: 135, distance_m: 0.05}
//       # also size_m, spec, direction (+1/-1, default +1), source (default mission:<file>)
//   end_hold_s: 1.0                    # stop commands after the last segment, then exit
#pragma once

#include <string>
#include <vector>

namespace occ::teleop {

struct Segment {
  double duration_s = 0.0;
  double linear_speed_m_s = 0.0;
  double linear_speed_end_m_s = 0.0;  // = linear_speed_m_s unless the segment is a ramp
  double angular_speed_rad_s = 0.0;
  bool deadman = true;
};

struct ObstacleAnnouncement {
  double at_s = 0.0;
  std::string kind;  // "concave", "convex", "iprofile", "step", "spec"
  double gamma_deg = 0.0;
  double size_m = 0.0;
  std::string spec;
  double distance_m = 0.0;
  int direction = 1;
  std::string source;
};

struct Mission {
  std::string file;
  std::string name;
  std::vector<Segment> segments;
  std::vector<ObstacleAnnouncement> obstacles;  // sorted by at_s
  double end_hold_s = 1.0;
  double duration_s() const;  // sum of the segments
};

// Throws ConfigError naming file, key and value.
Mission LoadMission(const std::string& path);
Mission ParseMission(const std::string& yaml, const std::string& origin);

struct MissionSample {
  double linear_speed_m_s = 0.0;
  double angular_speed_rad_s = 0.0;
  bool deadman = false;
  bool finished = false;  // past the last segment: stop (deadman released)
  int segment = -1;       // index of the current segment, -1 when finished
};

// The command at mission time t_s (t < 0 -> first segment; segments are half-open
// [start, end), so a boundary belongs to the next segment).
MissionSample SampleMission(const Mission& mission, double t_s);

// Plays obstacle announcements once each as mission time advances.
class ObstacleScheduler {
 public:
  explicit ObstacleScheduler(const Mission& mission) : mission_(mission) {}
  // Announcements with at_s <= t_s not yet returned, in order.
  std::vector<ObstacleAnnouncement> Due(double t_s);

 private:
  const Mission& mission_;
  size_t next_ = 0;
};

}  // namespace occ::teleop
