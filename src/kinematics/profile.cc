#include "kinematics/profile.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace occ::kin {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kPlate_m = 0.3;        // length of the lead-in and lead-out plates of presets
constexpr double kJoinTol_m = 1e-9;     // trimmed pieces must meet closer than this
constexpr double kInsideTol_m = 1e-12;  // a point is inside the steel's r-band below r - tol

using Vec = Eigen::Vector2d;

Vec Rot90(const Vec& v) { return Vec(-v.y(), v.x()); }
Vec Rotate(const Vec& v, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return Vec(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}
double Cross(const Vec& a, const Vec& b) { return a.x() * b.y() - a.y() * b.x(); }

[[noreturn]] void Fail(const std::string& spec, const std::string& why) {
  throw ProfileError("profile '" + spec + "': " + why);
}

double ParseNumber(const std::string& spec, const std::string& text) {
  size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    Fail(spec, "'" + text + "' is not a number");
  }
  if (used != text.size() || !std::isfinite(v)) Fail(spec, "'" + text + "' is not a number");
  return v;
}

// Plate directions: the second plate of an edge with interior angle gamma turns by
// pi - gamma (left, toward the robot, for a concave edge; right for a convex one).
Profile Edge(const std::string& spec, double gamma_deg) {
  const double turn = kPi - gamma_deg * kDegToRad;
  return {spec, {Vec(-kPlate_m, 0), Vec(0, 0), kPlate_m * Vec(std::cos(turn), std::sin(turn))}};
}

// A flat bar of thickness t standing on the plate, the robot going up one side, over
// the top and down the other.
Profile IProfile(const std::string& spec, double thickness_m) {
  return {spec, {Vec(-kPlate_m, 0), Vec(0, 0), Vec(0, -thickness_m), Vec(-kPlate_m, -thickness_m)}};
}

Profile Step(const std::string& spec, double height_m) {
  return {spec, {Vec(-kPlate_m, 0), Vec(0, 0), Vec(0, height_m), Vec(kPlate_m, height_m)}};
}

// Angle bar on the plate: web height 200 mm, thickness 6 mm, flange pointing away
// from the robot with `overhang` beyond the web (default 44 mm), flange 6 mm thick.
Profile LProfile(const std::string& spec, double overhang_m) {
  const double h = 0.200, t = 0.006, w = t + overhang_m;
  return {spec,
          {Vec(-kPlate_m, 0), Vec(0, 0), Vec(0, h), Vec(w, h), Vec(w, h - t), Vec(t, h - t),
           Vec(t, 0), Vec(t + kPlate_m, 0)}};
}

// T-bar on the plate: web height 200 mm, thickness 6 mm; the flange (8 mm thick)
// overhangs the web by `overhang` on both sides (default 47 mm). The robot climbs the
// web, runs along the flange's underside, round its edge, over the top and back down.
Profile TProfile(const std::string& spec, double overhang_m) {
  const double h = 0.200, t = 0.006, tf = 0.008, o = overhang_m;
  return {spec,
          {Vec(-kPlate_m, 0), Vec(0, 0), Vec(0, h), Vec(-o, h), Vec(-o, h + tf), Vec(t + o, h + tf),
           Vec(t + o, h), Vec(t, h), Vec(t, 0), Vec(t + kPlate_m, 0)}};
}

// Bulb flat: a 120 mm web (8 mm thick) with a bulb of plates on the far side of its top.
Profile Bulb(const std::string& spec) {
  return {spec,
          {Vec(-kPlate_m, 0), Vec(0, 0), Vec(0, 0.120), Vec(0.010, 0.128), Vec(0.022, 0.128),
           Vec(0.030, 0.120), Vec(0.030, 0.108), Vec(0.008, 0.092), Vec(0.008, 0),
           Vec(0.008 + kPlate_m, 0)}};
}

// Thesis Appendix A.5/D.10: 45° up, 90° apex, 45° down, legs of 210 mm.
Profile Triangle(const std::string& spec) {
  const double leg = 0.210, c = leg * std::sqrt(0.5);
  return {spec, {Vec(-kPlate_m, 0), Vec(0, 0), Vec(c, c), Vec(2 * c, 0), Vec(2 * c + kPlate_m, 0)}};
}

Profile Poly(const std::string& spec, const std::string& args) {
  Profile p{spec, {}};
  std::stringstream points(args);
  std::string point;
  while (std::getline(points, point, ';')) {
    const size_t comma = point.find(',');
    if (comma == std::string::npos) Fail(spec, "point '" + point + "' is not x,y");
    p.corners.emplace_back(ParseNumber(spec, point.substr(0, comma)) * 1e-3,
                           ParseNumber(spec, point.substr(comma + 1)) * 1e-3);
  }
  if (p.corners.size() < 2) Fail(spec, "needs at least two points");
  const Vec d = p.corners[1] - p.corners[0];
  if (!(d.x() > 0) || std::abs(d.y()) > 1e-12) Fail(spec, "the first segment must run along +x");
  return p;
}

void CheckCorners(const Profile& p) {
  for (size_t i = 0; i + 1 < p.corners.size(); ++i) {
    if ((p.corners[i + 1] - p.corners[i]).norm() < 1e-9) Fail(p.name, "repeated corner point");
  }
  for (size_t i = 1; i + 1 < p.corners.size(); ++i) {
    const Vec d0 = p.corners[i] - p.corners[i - 1], d1 = p.corners[i + 1] - p.corners[i];
    const double turn = std::atan2(Cross(d0, d1), d0.dot(d1));
    if (std::abs(turn) > kPi - 1e-9) Fail(p.name, "the surface folds back on itself");
  }
}

}  // namespace

Profile ProfileFromSpec(const std::string& spec) {
  const size_t colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string arg = colon == std::string::npos ? "" : spec.substr(colon + 1);
  const bool has_arg = colon != std::string::npos;
  auto number = [&](double fallback) { return has_arg ? ParseNumber(spec, arg) : fallback; };
  auto no_arg = [&]() {
    if (has_arg) Fail(spec, "'" + kind + "' takes no argument");
  };
  Profile p;
  if (kind == "flat") {
    no_arg();
    p = {spec, {Vec(-kPlate_m, 0), Vec(0, 0), Vec(kPlate_m, 0)}};
  } else if (kind == "concave") {
    const double g = number(std::nan(""));
    if (!(g >= 90.0 && g < 180.0)) Fail(spec, "a concave edge needs 90 <= DEG < 180");
    p = Edge(spec, g);
  } else if (kind == "convex") {
    const double g = number(std::nan(""));
    if (!(g > 180.0 && g <= 270.0)) Fail(spec, "a convex edge needs 180 < DEG <= 270");
    p = Edge(spec, g);
  } else if (kind == "iprofile") {
    const double t = number(10.0);
    if (!(t > 0.0 && t <= 500.0)) Fail(spec, "thickness must be in (0, 500] mm");
    p = IProfile(spec, t * 1e-3);
  } else if (kind == "step") {
    const double h = number(std::nan(""));
    if (!(std::abs(h) > 0.0 && std::abs(h) <= 500.0))
      Fail(spec, "height must be in [-500, 500] mm, not 0");
    p = Step(spec, h * 1e-3);
  } else if (kind == "lprofile") {
    const double o = number(44.0);
    if (!(o > 0.0 && o <= 500.0)) Fail(spec, "overhang must be in (0, 500] mm");
    p = LProfile(spec, o * 1e-3);
  } else if (kind == "tprofile") {
    const double o = number(47.0);
    if (!(o > 0.0 && o <= 500.0)) Fail(spec, "overhang must be in (0, 500] mm");
    p = TProfile(spec, o * 1e-3);
  } else if (kind == "bulb") {
    no_arg();
    p = Bulb(spec);
  } else if (kind == "triangle") {
    no_arg();
    p = Triangle(spec);
  } else if (kind == "poly") {
    p = Poly(spec, arg);
  } else {
    Fail(spec,
         "unknown kind '" + kind +
             "' (flat, concave:DEG, convex:DEG, iprofile:MM, step:MM, lprofile, tprofile, bulb, "
             "triangle, poly:x,y;...)");
  }
  CheckCorners(p);
  return p;
}

namespace {

double SegmentDistance(const Vec& x, const Vec& a, const Vec& b) {
  const Vec ab = b - a;
  const double t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (x - (a + t * ab)).norm();
}

// A raw offset piece before trimming, with the index of the steel segment it runs
// along (lines) or the corner it turns around (arcs).
struct RawPiece {
  PathPiece piece;
  int segment = -1;  // line: own segment
  int corner = -1;   // arc: corner index
  // Segments whose distance is exactly r all along the piece (its own plate; for an
  // arc, the two plates meeting at its corner): rounding there would look like contact.
  bool Skips(int j) const {
    return j == segment || (corner >= 0 && (j == corner - 1 || j == corner));
  }
};

Vec PiecePoint(const PathPiece& p, double u, double r) {
  if (!p.is_arc) return p.start + u * p.dir;
  const double sign = p.turn_rad < 0 ? -1.0 : 1.0;
  return p.start + r * Rotate(p.dir, sign * u / r);
}

// Signed clearance of the piece's point at u: distance to the nearest steel segment
// other than the one the piece rolls on, minus r (negative = inside the steel's band).
double Clearance(const RawPiece& raw, double u, const Profile& prof, double r) {
  const Vec x = PiecePoint(raw.piece, u, r);
  double d = std::numeric_limits<double>::infinity();
  for (size_t j = 0; j + 1 < prof.corners.size(); ++j) {
    if (raw.Skips(static_cast<int>(j))) continue;
    d = std::min(d, SegmentDistance(x, prof.corners[j], prof.corners[j + 1]));
  }
  return d - r;
}

// The boundary between an inside sample u_in and an outside one u_out, by bisection.
double Boundary(const RawPiece& raw, double u_in, double u_out, const Profile& prof, double r) {
  for (int i = 0; i < 200 && std::abs(u_out - u_in) > 0.0; ++i) {
    const double mid = 0.5 * (u_in + u_out);
    if (mid == u_in || mid == u_out) break;
    (Clearance(raw, mid, prof, r) < 0.0 ? u_in : u_out) = mid;
  }
  return u_out;
}

// Sub-intervals [u0, u1] of the piece that keep at least r from all other steel.
std::vector<std::pair<double, double>> Survivors(const RawPiece& raw, const Profile& prof,
                                                 double r) {
  const double len = raw.piece.length_m;
  const int n = std::max(32, static_cast<int>(std::ceil(len / 0.5e-3)));
  std::vector<std::pair<double, double>> out;
  bool open = false;
  double u_prev = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double u = len * k / n;
    const bool inside = Clearance(raw, u, prof, r) < -kInsideTol_m;
    if (!inside && !open) {
      out.push_back({k == 0 ? 0.0 : Boundary(raw, u_prev, u, prof, r), len});
      open = true;
    } else if (inside && open) {
      out.back().second = Boundary(raw, u, u_prev, prof, r);
      open = false;
    }
    u_prev = u;
  }
  return out;
}

std::vector<RawPiece> RawPieces(const Profile& p, double r) {
  std::vector<RawPiece> raw;
  const int n_seg = static_cast<int>(p.corners.size()) - 1;
  for (int i = 0; i < n_seg; ++i) {
    const Vec d = (p.corners[i + 1] - p.corners[i]).normalized();
    if (i > 0) {
      const Vec d_prev = (p.corners[i] - p.corners[i - 1]).normalized();
      const double turn = std::atan2(Cross(d_prev, d), d_prev.dot(d));
      if (turn < -1e-12) {  // convex corner: arc around it
        RawPiece arc;
        arc.piece.is_arc = true;
        arc.piece.start = p.corners[i];
        arc.piece.dir = Rot90(d_prev);
        arc.piece.turn_rad = turn;
        arc.piece.length_m = r * -turn;
        arc.corner = i;
        raw.push_back(arc);
      }
    }
    RawPiece line;
    line.piece.start = p.corners[i] + r * Rot90(d);
    line.piece.dir = d;
    line.piece.length_m = (p.corners[i + 1] - p.corners[i]).norm();
    line.segment = i;
    raw.push_back(line);
  }
  return raw;
}

PathPiece Trim(const PathPiece& p, double u0, double u1, double r) {
  PathPiece out = p;
  out.length_m = u1 - u0;
  if (p.is_arc) {
    const double sign = p.turn_rad < 0 ? -1.0 : 1.0;
    out.dir = Rotate(p.dir, sign * u0 / r);
    out.turn_rad = sign * out.length_m / r;
  } else {
    out.start = p.start + u0 * p.dir;
  }
  return out;
}

std::string Mm(const Vec& x) {
  std::ostringstream o;
  o.precision(4);
  o << "(" << x.x() * 1e3 << ", " << x.y() * 1e3 << ") mm";
  return o.str();
}

}  // namespace

OffsetPath::OffsetPath(const Profile& profile, double radius_m)
    : name_(profile.name), radius_m_(radius_m) {
  if (!(radius_m > 0.0)) Fail(profile.name, "wheel radius must be > 0");
  if (profile.corners.size() < 2) Fail(profile.name, "needs at least two corner points");
  const double r = radius_m;
  for (const RawPiece& raw : RawPieces(profile, r)) {
    const auto keep = Survivors(raw, profile, r);
    for (const auto& [u0, u1] : keep) {
      if (u1 - u0 < kJoinTol_m) continue;  // a touch, not a piece
      PathPiece piece = Trim(raw.piece, u0, u1, r);
      if (!pieces_.empty()) {
        const PathPiece& last = pieces_.back();
        const Vec end = PiecePoint(last, last.length_m, r);
        if ((end - PiecePoint(piece, 0.0, r)).norm() > kJoinTol_m) {
          Fail(profile.name,
               "a wheel of radius " + std::to_string(r * 1e3) + " mm does not fit near " + Mm(end));
        }
      }
      pieces_.push_back(piece);
    }
  }
  if (pieces_.empty() || pieces_.front().is_arc || pieces_.back().is_arc) {
    Fail(profile.name, "the wheel path must begin and end on a plate");
  }
  // s = 0 where the first corner feature begins: the end of the first plate's line.
  double s = -pieces_.front().length_m;
  for (PathPiece& p : pieces_) {
    p.s_begin_m = s;
    s += p.length_m;
  }
  s_last_feature_m_ = pieces_.size() > 1 ? pieces_.back().s_begin_m : 0.0;
}

int OffsetPath::PieceIndex(double s_m, int* piece_hint) const {
  const int n = static_cast<int>(pieces_.size());
  if (s_m < pieces_.front().s_begin_m) return -1;
  if (s_m >= pieces_.back().s_begin_m + pieces_.back().length_m) return n;
  int i = piece_hint ? std::clamp(*piece_hint, 0, n - 1) : 0;
  if (!piece_hint) {
    auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s_m,
                               [](double s, const PathPiece& p) { return s < p.s_begin_m; });
    i = static_cast<int>(it - pieces_.begin()) - 1;
  } else {
    while (i > 0 && s_m < pieces_[i].s_begin_m) --i;
    while (i + 1 < n && s_m >= pieces_[i + 1].s_begin_m) ++i;
    *piece_hint = i;
  }
  return i;
}

void OffsetPath::Evaluate(double s_m, int* piece_hint, Vec* point, Vec* tangent) const {
  const int n = static_cast<int>(pieces_.size());
  const int i = PieceIndex(s_m, piece_hint);
  if (i < 0 || i >= n) {  // straight extrapolation of the first or last plate
    const PathPiece& p = i < 0 ? pieces_.front() : pieces_.back();
    *point = p.start + (s_m - p.s_begin_m) * p.dir;
    *tangent = p.dir;
    return;
  }
  const PathPiece& p = pieces_[i];
  const double u = s_m - p.s_begin_m;
  if (!p.is_arc) {
    *point = p.start + u * p.dir;
    *tangent = p.dir;
    return;
  }
  const double sign = p.turn_rad < 0 ? -1.0 : 1.0;
  const Vec radial = Rotate(p.dir, sign * u / radius_m_);
  *point = p.start + radius_m_ * radial;
  *tangent = sign * Rot90(radial);
}

Vec OffsetPath::Point(double s_m) const {
  Vec x, t;
  Evaluate(s_m, nullptr, &x, &t);
  return x;
}

Vec OffsetPath::Tangent(double s_m) const {
  Vec x, t;
  Evaluate(s_m, nullptr, &x, &t);
  return t;
}

Vec OffsetPath::Normal(double s_m) const {
  const int n = static_cast<int>(pieces_.size());
  const int i = PieceIndex(s_m, nullptr);
  if (i < 0 || i >= n) return Rot90(i < 0 ? pieces_.front().dir : pieces_.back().dir);
  const PathPiece& p = pieces_[i];
  if (!p.is_arc) return Rot90(p.dir);
  const double sign = p.turn_rad < 0 ? -1.0 : 1.0;
  return -sign * Rotate(p.dir, sign * (s_m - p.s_begin_m) / radius_m_);
}

double OffsetPath::s_min_m() const { return pieces_.front().s_begin_m; }
double OffsetPath::s_max_m() const { return pieces_.back().s_begin_m + pieces_.back().length_m; }
double OffsetPath::s_last_feature_m() const { return s_last_feature_m_; }

}  // namespace occ::kin
