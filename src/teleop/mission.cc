#include "teleop/mission.h"

#include <algorithm>
#include <cmath>

#include "common/config.h"

namespace occ::teleop {
namespace {

constexpr double kPi = 3.14159265358979323846;

Segment ReadSegment(const ConfigReader& c) {
  Segment s;
  s.linear_speed_m_s = c.GetDouble("linear_speed_m_s", 0.0, Range::Closed(-1.0, 1.0));
  s.linear_speed_end_m_s =
      c.GetDouble("linear_speed_end_m_s", s.linear_speed_m_s, Range::Closed(-1.0, 1.0));
  s.angular_speed_rad_s = c.GetDouble("angular_speed_rad_s", 0.0, Range::Closed(-10.0, 10.0));
  s.deadman = c.GetBool("deadman", true);
  const int given = int{c.Has("duration_s")} + int{c.Has("distance_m")} + int{c.Has("angle_deg")};
  if (given != 1) {
    c.Fail("duration_s", "give exactly one of duration_s, distance_m, angle_deg");
  }
  if (c.Has("linear_speed_end_m_s") && !c.Has("duration_s")) {
    c.Fail("linear_speed_end_m_s", "a ramp needs duration_s");
  }
  if (c.Has("duration_s")) {
    s.duration_s = c.GetDouble("duration_s", Range::Positive());
  } else if (c.Has("distance_m")) {
    const double d = c.GetDouble("distance_m", Range::Positive());
    if (s.linear_speed_m_s == 0.0) c.Fail("distance_m", "needs a non-zero linear_speed_m_s");
    s.duration_s = d / std::abs(s.linear_speed_m_s);
  } else {
    const double a = c.GetDouble("angle_deg", Range::Positive());
    if (s.angular_speed_rad_s == 0.0) c.Fail("angle_deg", "needs a non-zero angular_speed_rad_s");
    s.duration_s = a * kPi / 180.0 / std::abs(s.angular_speed_rad_s);
  }
  c.Finish();
  return s;
}

ObstacleAnnouncement ReadObstacle(const ConfigReader& c, const std::string& file) {
  ObstacleAnnouncement o;
  o.at_s = c.GetDouble("at_s", Range::NonNegative());
  o.kind = c.GetEnum("kind", {"concave", "convex", "iprofile", "step", "spec"}, "");
  o.gamma_deg = c.GetDouble("gamma_deg", 0.0, Range::Closed(0.0, 360.0));
  o.size_m = c.GetDouble("size_m", 0.0, Range::NonNegative());
  o.spec = c.GetString("spec", "");
  o.distance_m = c.GetDouble("distance_m", Range::NonNegative());
  o.direction = static_cast<int>(c.GetInt("direction", 1, -1, 1));
  o.source = c.GetString("source", "mission:" + file);
  if (o.direction == 0) c.Fail("direction", "value 0 is not a direction (must be 1 or -1)");
  if ((o.kind == "concave" || o.kind == "convex") && o.gamma_deg <= 0.0) {
    c.Fail("gamma_deg", "a " + o.kind + " edge needs its interior angle gamma_deg");
  }
  if (o.kind == "spec" && o.spec.empty()) c.Fail("spec", "kind 'spec' needs a spec");
  c.Finish();
  return o;
}

Mission ReadMission(const ConfigReader& c) {
  Mission m;
  m.file = c.file();
  m.name = c.GetString("name", "");
  c.GetString("description", "");
  for (const ConfigReader& s : c.Children("segments")) m.segments.push_back(ReadSegment(s));
  if (m.segments.empty()) c.Fail("segments", "a mission needs at least one segment");
  if (c.Has("obstacles")) {
    for (const ConfigReader& o : c.Children("obstacles")) {
      m.obstacles.push_back(ReadObstacle(o, m.file));
    }
  }
  m.end_hold_s = c.GetDouble("end_hold_s", m.end_hold_s, Range::Closed(0.0, 60.0));
  c.Finish();
  std::stable_sort(m.obstacles.begin(), m.obstacles.end(),
                   [](const auto& a, const auto& b) { return a.at_s < b.at_s; });
  return m;
}

}  // namespace

double Mission::duration_s() const {
  double t = 0.0;
  for (const Segment& s : segments) t += s.duration_s;
  return t;
}

Mission LoadMission(const std::string& path) { return ReadMission(ConfigReader::FromFile(path)); }

Mission ParseMission(const std::string& yaml, const std::string& origin) {
  return ReadMission(ConfigReader::FromString(yaml, origin));
}

MissionSample SampleMission(const Mission& mission, double t_s) {
  double start = 0.0;
  for (size_t i = 0; i < mission.segments.size(); ++i) {
    const Segment& s = mission.segments[i];
    if (t_s < start + s.duration_s) {
      MissionSample out;
      out.deadman = s.deadman;
      const double f = (t_s - start) / s.duration_s;  // ramp: linear over the segment
      const double v =
          s.linear_speed_m_s + std::max(0.0, f) * (s.linear_speed_end_m_s - s.linear_speed_m_s);
      out.linear_speed_m_s = s.deadman ? v : 0.0;
      out.angular_speed_rad_s = s.deadman ? s.angular_speed_rad_s : 0.0;
      out.segment = static_cast<int>(i);
      return out;
    }
    start += s.duration_s;
  }
  MissionSample done;
  done.finished = true;
  return done;
}

std::vector<ObstacleAnnouncement> ObstacleScheduler::Due(double t_s) {
  std::vector<ObstacleAnnouncement> out;
  while (next_ < mission_.obstacles.size() && mission_.obstacles[next_].at_s <= t_s) {
    out.push_back(mission_.obstacles[next_++]);
  }
  return out;
}

}  // namespace occ::teleop
