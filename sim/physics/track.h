// Track files (sim/tracks/*.yaml): the profile, the test ground's orientation, the start
// and end of the run, the drive speed and the obstacle announcements. Loaded once through
// ConfigReader; every error names the file, the key and the value.
#pragma once

#include <string>
#include <vector>

#include "kinematics/profile.h"

namespace occ::sim {

// An announcement on OCC_OBSTACLE for runs whose obstacle source is the track.
struct ObstacleAnnouncement {
  std::string kind;  // "concave", "convex", "iprofile", "step", "spec"
  double gamma_deg = 0.0;
  double size_m = 0.0;
  std::string spec;                  // for kind "spec"
  int edge = 0;                      // index into CornerEdges() of the track's path
  double announce_distance_m = 0.1;  // leading-wheel travel before the edge begins
};

struct Track {
  std::string source_file;
  std::string spec;  // kinematics profile SPEC (plates: "poly:x0,y0;...")
  // Rotation of the test ground about the lateral axis [deg]: 0 = horizontal floor
  // (gravity presses the robot on), 90 = vertical wall driving up, -90 = driving down,
  // 180 = overhead. Gravity in the profile frame is g * (-sin, -cos) of this angle.
  double slope_deg = 0.0;
  double start_s_m = -0.2;        // front wheel centre at start (s = 0 at the first corner feature)
  double end_s_m = 0.2;           // the run is over when the rear wheel centre passes this
  double drive_speed_m_s = 0.01;  // rim speed of the leading wheels (optional, default 10 mm/s)
  std::vector<ObstacleAnnouncement> obstacles;
};

Track LoadTrack(const std::string& path);
Track ParseTrack(const std::string& yaml, const std::string& origin);

// A corner feature group the robot meets as one obstacle: [begin, end] in path arc
// length (a concave kink has begin == end). Features closer than `merge_gap_m` (the
// wheel distance: the robot spans both) form one edge.
struct EdgeSpan {
  double begin_s_m = 0.0;
  double end_s_m = 0.0;
};
std::vector<EdgeSpan> CornerEdges(const kin::OffsetPath& path, double merge_gap_m);

}  // namespace occ::sim
