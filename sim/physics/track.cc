#include "sim/physics/track.h"

#include <cmath>
#include <string>

#include "common/config.h"

namespace occ::sim {
namespace {

ObstacleAnnouncement ReadObstacle(const ConfigReader& c) {
  ObstacleAnnouncement o;
  o.kind = c.GetEnum("kind", {"concave", "convex", "iprofile", "step", "spec"}, "spec");
  o.gamma_deg = c.GetDouble("gamma_deg", 0.0, Range::Closed(0.0, 360.0));
  o.size_m = c.GetDouble("size_m", 0.0, Range::Closed(0.0, 0.5));
  o.spec = c.GetString("spec", "");
  o.edge = static_cast<int>(c.GetInt("edge", 0, 1000));
  o.announce_distance_m = c.GetDouble("announce_distance_m", 0.1, Range::Closed(0.0, 10.0));
  if ((o.kind == "concave" && !(o.gamma_deg >= 90.0 && o.gamma_deg < 180.0)) ||
      (o.kind == "convex" && !(o.gamma_deg > 180.0 && o.gamma_deg <= 270.0))) {
    c.Fail("gamma_deg", "value " + std::to_string(o.gamma_deg) + " does not fit kind " + o.kind);
  }
  if (o.kind == "spec" && o.spec.empty()) c.Fail("spec", "kind 'spec' needs a spec");
  c.Finish();
  return o;
}

Track ReadTrack(const ConfigReader& c) {
  Track t;
  t.source_file = c.file();
  t.spec = c.GetString("spec");
  try {
    const kin::Profile profile = kin::ProfileFromSpec(t.spec);
    (void)profile;
  } catch (const kin::ProfileError& e) {
    c.Fail("spec", "value '" + t.spec + "': " + e.what());
  }
  t.slope_deg = c.GetDouble("slope_deg", 0.0, Range::Closed(-180.0, 180.0));
  t.start_s_m = c.GetDouble("start_s_m", Range::Closed(-10.0, 10.0));
  t.end_s_m = c.GetDouble("end_s_m", Range::Closed(-10.0, 10.0));
  t.drive_speed_m_s = c.GetDouble("drive_speed_m_s", 0.01, {0.0, 0.2, true, false});
  if (c.Has("obstacles")) {
    for (const ConfigReader& o : c.Children("obstacles")) t.obstacles.push_back(ReadObstacle(o));
  }
  c.Finish();
  if (!(t.end_s_m > t.start_s_m)) {
    c.Fail("end_s_m", "value " + std::to_string(t.end_s_m) + " must be beyond start_s_m");
  }
  return t;
}

}  // namespace

Track LoadTrack(const std::string& path) { return ReadTrack(ConfigReader::FromFile(path)); }

Track ParseTrack(const std::string& yaml, const std::string& origin) {
  return ReadTrack(ConfigReader::FromString(yaml, origin));
}

std::vector<EdgeSpan> CornerEdges(const kin::OffsetPath& path, double merge_gap_m) {
  std::vector<EdgeSpan> features;
  const auto& pieces = path.pieces();
  for (size_t i = 0; i < pieces.size(); ++i) {
    const kin::PathPiece& p = pieces[i];
    if (p.is_arc) {
      features.push_back({p.s_begin_m, p.s_begin_m + p.length_m});
    } else if (i > 0 && !pieces[i - 1].is_arc) {
      const Eigen::Vector2d& d0 = pieces[i - 1].dir;
      const double cross = d0.x() * p.dir.y() - d0.y() * p.dir.x();
      if (std::abs(cross) > 1e-9 || d0.dot(p.dir) < 0) {
        features.push_back({p.s_begin_m, p.s_begin_m});
      }
    }
  }
  std::vector<EdgeSpan> edges;
  for (const EdgeSpan& f : features) {
    if (!edges.empty() && f.begin_s_m - edges.back().end_s_m < merge_gap_m) {
      edges.back().end_s_m = f.end_s_m;
    } else {
      edges.push_back(f);
    }
  }
  return edges;
}

}  // namespace occ::sim
