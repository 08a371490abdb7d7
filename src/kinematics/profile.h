// Plate profiles and the wheel-centre offset path (docs/DESIGN.md §2). No LCM inside.
//
// A profile is a polyline of straight plates: corner points in travel order, the
// robot on the left of the travel direction (the surface normal is the travel
// direction rotated +90°), starting toward +x with the surface below it.
// Units: metres and radians everywhere in the API; the CLI speaks millimetres/degrees.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

namespace occ::kin {

class ProfileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Profile {
  std::string name;                      // the SPEC it came from, e.g. "concave:90"
  std::vector<Eigen::Vector2d> corners;  // plate corner points in travel order [m]
};

// Parses a SPEC: flat, concave:DEG, convex:DEG, iprofile:THICKNESS_MM, step:HEIGHT_MM,
// lprofile, tprofile, bulb, triangle, poly:x0,y0;x1,y1;... (mm). Throws ProfileError
// naming the SPEC and what is wrong with it.
Profile ProfileFromSpec(const std::string& spec);

// One piece of the offset path: a line, or an arc of radius r around a convex corner.
struct PathPiece {
  bool is_arc = false;
  double s_begin_m = 0.0;  // arc length where the piece begins
  double length_m = 0.0;
  Eigen::Vector2d start;  // line: start point; arc: centre of the circle (the corner)
  Eigen::Vector2d dir;    // line: unit direction; arc: unit vector centre -> start point
  double turn_rad = 0.0;  // arc: signed angle swept (negative = clockwise, convex)
};

// The curve traced by a wheel centre at distance r from the steel: lines along the
// plates, arcs at convex corners, kinks at concave corners, with local loops trimmed.
// Arc length s = 0 where the first corner feature begins (the kink or the arc start);
// s < 0 on the first plate.
class OffsetPath {
 public:
  OffsetPath(const Profile& profile, double radius_m);

  Eigen::Vector2d Point(double s_m) const;    // extrapolates straight past both ends
  Eigen::Vector2d Tangent(double s_m) const;  // unit travel direction
  Eigen::Vector2d Normal(double s_m) const;  // unit surface normal at the contact (away from steel)
  double s_min_m() const;                    // start of the path (first plate's start)
  double s_max_m() const;                    // end of the path
  double s_last_feature_m() const;           // where the last corner feature ends
  const std::vector<PathPiece>& pieces() const { return pieces_; }
  double radius_m() const { return radius_m_; }
  const std::string& name() const { return name_; }  // the profile's name (for messages)

  // Point and unit tangent at s in one call. `piece_hint` (may be null) is the index
  // of the piece found last time: callers that move along the path in small steps
  // pass the same int every call and get O(1) look-ups. At a junction of two pieces
  // the later piece is used (the forward tangent).
  void Evaluate(double s_m, int* piece_hint, Eigen::Vector2d* point,
                Eigen::Vector2d* tangent) const;

 private:
  int PieceIndex(double s_m, int* piece_hint) const;  // -1 before the path, size() after

  std::string name_;
  std::vector<PathPiece> pieces_;
  double radius_m_ = 0.0;
  double s_last_feature_m_ = 0.0;
};

}  // namespace occ::kin
