// The cascade composed in one process on memq://: the simulator's physics library in
// lockstep with the real drivetrain, planar control and mission nodes (the same classes
// the binaries run). The multi-process version over udpm is cascade_sim_test.sh.
// Built twice: CASCADE_FULL_MISSION (label integration, 0.5 s in release, too slow for
// the Debug sanitizer build) runs the whole acceptance mission; the unit build checks a
// short lockstep run for determinism, under the sanitizers too.
#include <gtest/gtest.h>

#include <cmath>
#include <lcm/lcm-cpp.hpp>
#include <vector>

#include "common/node.h"
#include "common/robot_config.h"
#include "drivetrain/drivetrain_node.h"
#include "occ/motor_cmd_t.hpp"
#include "planar_control/planar_node.h"
#include "sim/node/sim_lcm.h"
#include "sim/physics/simulator.h"
#include "sim/physics/track.h"
#include "teleop/teleop_node.h"

namespace occ {
namespace {

struct RunResult {
  sim::Truth start, end;
  double max_speed_last_half_s_m_s = 0.0;  // over the last 0.5 s
  double max_yaw_change_last_half_s_rad = 0.0;
  bool commands_zero_at_end = false;
  bool mission_done = false;
  int64_t ticks = 0;
  std::vector<sim::Truth> trace;  // after every tick
};

RunResult RunMission(const std::string& mission_file, double duration_s) {
  const RobotConfig robot = LoadRobotConfig("config/robot.yaml");
  const sim::Track track = sim::LoadTrack("test/planar_control/flat_plate.yaml");
  sim::SimOptions options;
  options.seed = 1;
  sim::Simulator simulator(robot, track, options);

  lcm::LCM lcm("memq://");
  drivetrain::DrivetrainNode drive(lcm, drivetrain::LoadDrivetrainConfig("config/drivetrain.yaml"),
                                   drivetrain::ModelFromRobot(robot), channel::kWheelPlan);
  planar::PlanarNode plan(lcm, planar::LoadPlanarConfig("config/planar_control.yaml", robot));
  teleop::MissionNode mission(lcm, teleop::LoadMission(mission_file));
  mission.SubscribeTicks();
  MotorCommand cmd;
  Subscribe<motor_cmd_t>(lcm, channel::kMotorCmd, 100,
                         [&](const motor_cmd_t& m) { cmd = FromLcm(m); });

  RunResult r;
  r.start = simulator.truth();
  std::vector<sim::Truth>& trace = r.trace;
  const int64_t ticks = std::llround(duration_s / simulator.tick_s());
  // Until the duration, or the mission source has sent its last stop and exits (a real
  // planar control would then wait teleop_sync_wait_s once and go on without it).
  int64_t k = 0;
  for (; k < ticks && !mission.done(); ++k) {
    const motor_state_t state = sim::ToLcm(simulator.sensors());
    const int64_t expected_seq = state.seq;
    lcm.publish(channel::kMotorState, &state);
    while (lcm.handleTimeout(0) > 0) {
    }
    // Lockstep: every tick is answered within the same drain, nothing waits.
    EXPECT_FALSE(plan.waiting()) << "tick " << k;
    EXPECT_EQ(cmd.seq, expected_seq) << "tick " << k;
    simulator.Step(cmd.velocity_rad_s, cmd.enable);
    trace.push_back(simulator.truth());
  }
  r.end = simulator.truth();
  for (const sim::Truth& t : trace) {
    if (t.time_s < r.end.time_s - 0.5) continue;
    r.max_speed_last_half_s_m_s = std::max(r.max_speed_last_half_s_m_s, std::abs(t.speed_m_s));
    r.max_yaw_change_last_half_s_rad =
        std::max(r.max_yaw_change_last_half_s_rad, std::abs(t.yaw_rad - r.end.yaw_rad));
  }
  r.commands_zero_at_end = !cmd.enable && cmd.velocity_rad_s == std::array<double, 4>{};
  r.ticks = k;
  r.mission_done = mission.done();
  EXPECT_EQ(drive.counters().stale, 0);  // the set-points never went stale
  return r;
}

#ifdef CASCADE_FULL_MISSION
TEST(CascadeInProcess, StraightTurnStopMissionMeetsDistanceAndHeadingAndEndsAtRest) {
  // 15 s straight + 7.85 s turn + 2 s stop + 0.5 s of stops before the source exits.
  const RunResult r = RunMission("config/missions/straight_turn_stop.yaml", 25.5);
  EXPECT_TRUE(r.mission_done);
  const double dist =
      std::hypot(r.end.plane_x_m - r.start.plane_x_m, r.end.plane_y_m - r.start.plane_y_m);
  const double heading = r.end.yaw_rad - r.start.yaw_rad;
  RecordProperty("distance_mm", std::to_string(1e3 * dist));
  RecordProperty("heading_deg", std::to_string(heading * 180.0 / M_PI));
  EXPECT_NEAR(dist, 0.300, 0.01 * 0.300);           // issue 5: within 1 %
  EXPECT_NEAR(heading, M_PI / 2, 0.05 * M_PI / 2);  // issue 5: within 5 %
  // At rest: under 1 mm/s (against 20 mm/s) and under 0.05 deg of turn (against 11.5 deg/s)
  // over the last 0.5 s.
  EXPECT_LT(r.max_speed_last_half_s_m_s, 1e-3);
  EXPECT_LT(r.max_yaw_change_last_half_s_rad, 0.05 * M_PI / 180.0);
  EXPECT_TRUE(r.commands_zero_at_end);
  std::printf("distance %.3f mm, heading %.3f deg over %ld ticks\n", 1e3 * dist,
              heading * 180.0 / M_PI, static_cast<long>(r.ticks));
}

// Thesis Table 3.1 No.4 as a mission: turns on the spot of +90 and -90 deg leave the
// heading where it was and do not translate; then 10 s at v = 20 mm/s, omega = 0.1 rad/s
// is an arc of radius v / omega = 0.2 m through 1 rad: chord 2 R sin(0.5) = 191.8 mm at
// half the turn. Bounds as for the acceptance mission: 1 % on lengths, 5 % on angles.
TEST(CascadeInProcess, CurvesMissionTurnsBackOnTheSpotAndFollowsTheCommandedArc) {
  const teleop::Mission m = teleop::LoadMission("config/missions/t31_no4_curves.yaml");
  const RunResult r =
      RunMission("config/missions/t31_no4_curves.yaml", m.duration_s() + m.end_hold_s + 0.1);
  EXPECT_TRUE(r.mission_done);
  const double spot_turns_s = m.segments[0].duration_s + m.segments[1].duration_s +
                              m.segments[2].duration_s + m.segments[3].duration_s;
  const sim::Truth* before_curve = nullptr;
  for (const sim::Truth& t : r.trace) {
    if (t.time_s <= spot_turns_s) before_curve = &t;
  }
  ASSERT_NE(before_curve, nullptr);
  EXPECT_NEAR(before_curve->yaw_rad - r.start.yaw_rad, 0.0, 0.05 * M_PI / 2);
  EXPECT_NEAR(before_curve->plane_x_m - r.start.plane_x_m, 0.0, 0.001);
  const double chord = std::hypot(r.end.plane_x_m - before_curve->plane_x_m,
                                  r.end.plane_y_m - before_curve->plane_y_m);
  const double turned = r.end.yaw_rad - before_curve->yaw_rad;
  const double chord_angle = std::atan2(r.end.plane_y_m - before_curve->plane_y_m,
                                        r.end.plane_x_m - before_curve->plane_x_m) -
                             before_curve->yaw_rad;
  std::printf(
      "after the spot turns: yaw %.3f deg; arc: chord %.2f mm at %.2f deg, turned %.2f deg\n",
      (before_curve->yaw_rad - r.start.yaw_rad) * 180.0 / M_PI, 1e3 * chord,
      chord_angle * 180.0 / M_PI, turned * 180.0 / M_PI);
  EXPECT_NEAR(chord, 2 * 0.2 * std::sin(0.5), 0.01 * 2 * 0.2 * std::sin(0.5));
  EXPECT_NEAR(turned, 1.0, 0.05);
  EXPECT_NEAR(chord_angle, 0.5, 0.05 * 0.5);
}

#else
TEST(CascadeInProcess, LockstepRunIsDeterministicAndDrivesTheCommandedSpeed) {
  const RunResult a = RunMission("config/missions/straight_turn_stop.yaml", 2.0);
  const RunResult b = RunMission("config/missions/straight_turn_stop.yaml", 2.0);
  // 2 s at 20 mm/s after a 0.2 s ramp at 0.1 m/s^2: 40 mm - 2 mm.
  EXPECT_NEAR(a.end.plane_x_m - a.start.plane_x_m, 0.038, 0.01 * 0.038);
  EXPECT_EQ(a.end.plane_x_m, b.end.plane_x_m);
  EXPECT_EQ(a.end.plane_y_m, b.end.plane_y_m);
  EXPECT_EQ(a.end.yaw_rad, b.end.yaw_rad);
}
#endif

}  // namespace
}  // namespace occ
