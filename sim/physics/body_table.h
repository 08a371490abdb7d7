// The rigid body on the offset path as a function of one regular coordinate.
//
// The body's single degree of freedom along the profile is sigma = (s_front + s_rear) / 2,
// the mean arc length of the two wheel centres. s_front alone is singular where the front
// wheel must wait while the rear one climbs (end of a concave 90° edge: ds_rear/ds_front
// -> infinity); sigma stays regular as long as neither centre backs up. For each sigma the
// table holds the configuration (|p_front - p_rear| = a on the offset path, both centres
// at distance r from the steel) and its derivatives, from which the dynamics follow:
// generalised mass M = m |dc/dsigma|^2 + I_pitch (dtheta/dsigma)^2 (kinetic energy of the
// body), the Jacobians ds_i/dsigma and dtheta/dsigma of the generalised forces.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "kinematics/profile.h"

namespace occ::sim {

struct BodyPose {
  double sigma_m = 0.0;
  double s_front_m = 0.0, s_rear_m = 0.0;
  double pitch_rad = 0.0;           // direction rear -> front centre, from +x, unwrapped
  double ds_front = 1.0;            // ds_front / dsigma
  double ds_rear = 1.0;             // ds_rear / dsigma
  double dpitch = 0.0;              // dtheta / dsigma [rad/m]
  double ddpitch = 0.0;             // d2theta / dsigma2 [rad/m^2]
  Eigen::Vector2d com;              // centre of mass [m]
  Eigen::Vector2d dcom;             // dcom / dsigma
  Eigen::Vector2d ddcom;            // d2com / dsigma2 [1/m]
  double mass_kg = 0.0;             // generalised mass M(sigma) [kg]
  double dmass_kg_m = 0.0;          // dM / dsigma [kg/m]
  double inv_mass_1_kg = 0.0;       // 1 / M [1/kg]
  Eigen::Vector2d p_front, p_rear;  // wheel centres
  Eigen::Vector2d n_front, n_rear;  // surface normals at the contacts (away from the steel)
  Eigen::Vector2d t_front, t_rear;  // unit travel directions
};

// The part of a pose the equations of motion need on every evaluation.
struct BodyJacobians {
  double ds_front = 1.0, ds_rear = 1.0, dpitch = 0.0;
  Eigen::Vector2d dcom;
  double mass_kg = 0.0, dmass_kg_m = 0.0;
  double inv_mass_1_kg = 0.0;  // 1 / M
};

struct BodyParamsForTable {
  double wheel_distance_m = 0.05;
  double l_front_m = 0.025;  // front axle - COM along the body
  double l_rear_m = 0.025;
  double com_height_m = 0.0;  // COM offset from the wheel-centre line, along the body normal
  double mass_kg = 7.5;
  double pitch_inertia_kg_m2 = 0.0116;
};

class BodyTable {
 public:
  // Rows from the configuration with front centre at s_front_begin to the one with the
  // rear centre at s_rear_end, every `step_m` of sigma. Throws kin::ProfileError where no
  // rigid configuration exists (the chord cannot reach a) or the rear would back up.
  BodyTable(const kin::OffsetPath& path, const BodyParamsForTable& params, double s_front_begin_m,
            double s_rear_end_m, double step_m);

  // Linear interpolation; beyond the ends the robot is on a straight plate: positions
  // extrapolate, derivatives hold.
  BodyPose At(double sigma_m) const;
  BodyJacobians JacobiansAt(double sigma_m) const;
  // Sigma of the configuration whose front centre is at s_front (bisection on the table).
  double SigmaForFront(double s_front_m) const;
  double sigma_begin_m() const { return rows_.front().sigma_m; }
  double sigma_end_m() const { return rows_.back().sigma_m; }
  double step_m() const { return step_m_; }
  const std::vector<BodyPose>& rows() const { return rows_; }

 private:
  std::vector<BodyPose> rows_;
  double step_m_ = 0.0;
  double inv_step_ = 0.0;
};

// Inline: the equations of motion call it on every evaluation.
inline BodyJacobians BodyTable::JacobiansAt(double sigma_m) const {
  const double x = (sigma_m - rows_.front().sigma_m) * inv_step_;
  const size_t last = rows_.size() - 1;
  size_t j = 0;
  double w = 0.0;
  if (x >= double(last)) {
    j = last - 1;
    w = 1.0;
  } else if (x > 0.0) {
    j = static_cast<size_t>(x);
    w = x - double(j);
  }
  const BodyPose& a = rows_[j];
  const BodyPose& b = rows_[j + 1];
  BodyJacobians out;
  out.ds_front = a.ds_front + w * (b.ds_front - a.ds_front);
  out.ds_rear = a.ds_rear + w * (b.ds_rear - a.ds_rear);
  out.dpitch = a.dpitch + w * (b.dpitch - a.dpitch);
  out.dcom = a.dcom + w * (b.dcom - a.dcom);
  out.mass_kg = a.mass_kg + w * (b.mass_kg - a.mass_kg);
  out.dmass_kg_m = a.dmass_kg_m + w * (b.dmass_kg_m - a.dmass_kg_m);
  out.inv_mass_1_kg = a.inv_mass_1_kg + w * (b.inv_mass_1_kg - a.inv_mass_1_kg);
  return out;
}

}  // namespace occ::sim
