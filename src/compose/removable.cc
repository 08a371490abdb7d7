#include "compose/removable.h"

namespace occ::compose {

double TorqueNoiseSigma(const RobotConfig& robot) {
  return drivetrain::NominalWheelTorque(robot, robot.current_noise_a);
}

double CommonModeMargin(const ComposeConfig& c) {
  return c.feedback.margin_nm + 4.0 * TorqueNoiseSigma(c.robot);
}

JudgeLimits LimitsOf(const ComposeConfig& c) {
  const RobotConfig& r = c.robot;
  JudgeLimits out;
  out.noise_nm = 4.0 * TorqueNoiseSigma(r);
  out.margin_nm = CommonModeMargin(c);
  out.current_limit_nm = drivetrain::NominalWheelTorque(r, r.controller.current_limit_a);
  return out;
}

const char* ToString(NotApplicable why) {
  switch (why) {
    case NotApplicable::kNo:
      return "";
    case NotApplicable::kWithinMargin:
      return "within margin";
    case NotApplicable::kCurrentLimit:
      return "current limit";
  }
  return "?";
}

namespace {

Removable Judge(double run, double uncontrolled, double floor_nm, const JudgeLimits& limits) {
  Removable out;
  out.reduction = sim::RemovableReduction(run, uncontrolled, floor_nm, limits.margin_nm);
  if (!out.reduction) out.why = NotApplicable::kWithinMargin;
  return out;
}

}  // namespace

Removable RemovablePeak(const sim::EdgeMeasures& run, const sim::EdgeMeasures& uncontrolled,
                        const sim::EdgeMeasures& reference, const JudgeLimits& limits) {
  Removable out = Judge(run.edge_peak_nm, uncontrolled.edge_peak_nm, reference.common_nm, limits);
  if (out.reduction && uncontrolled.peak_abs_nm >= limits.current_limit_nm - limits.noise_nm) {
    out.reduction.reset();
    out.why = NotApplicable::kCurrentLimit;
  }
  return out;
}

Removable RemovableFight(const sim::EdgeMeasures& run, const sim::EdgeMeasures& uncontrolled,
                         const sim::EdgeMeasures& reference, const JudgeLimits& limits) {
  return Judge(run.fight_nm, uncontrolled.fight_nm, reference.fight_nm, limits);
}

ReferenceRun RunReference(const ComposeConfig& c, sim::Drive drive, double max_time_s) {
  sim::Simulator sim(c.sim_robot, c.track, c.sim);
  const sim::RunResult r = sim::RunTrack(&sim, drive, c.speed_m_s, max_time_s);
  ReferenceRun out;
  for (const auto& span : sim::CornerEdges(sim.path(), c.sim_robot.geometry.wheel_distance_m)) {
    out.edges.push_back(sim::MeasureEdge(r.samples, {span.begin_s_m, span.end_s_m}));
  }
  const drivetrain::DrivetrainModel model = drivetrain::ModelFromRobot(c.sim_robot);
  out.slip = sim::Slip(drivetrain::MotorTravelToWheel(r.motor_travel_rad, model),
                       c.sim_robot.geometry.wheel_radius_m, r.real_distance_m);
  out.finished = r.finished;
  out.stalled = r.stalled;
  return out;
}

}  // namespace occ::compose
