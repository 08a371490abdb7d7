// Unit tests of the simulator physics: geometry against the kinematics library, file
// validation, command handling, the thesis' flat and vertical torque tests (No.2, No.3),
// the energy balance on a short run, and the §8 measures on synthetic samples.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "common/config.h"
#include "kinematics/configuration.h"
#include "sim/physics/measures.h"
#include "sim_test_util.h"

namespace occ::sim {
namespace {

using testing::FlatTrack;
using testing::ShippedRobot;
constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.81;

TEST(BodyTable, AgreesWithTheKinematicsConfigurationTableOnTheReferenceTrack) {
  const RobotConfig robot = ShippedRobot();
  const Track track = LoadTrack("sim/tracks/reference.yaml");
  SimOptions o;
  Simulator sim(robot, track, o);
  const kin::ConfigurationTable kin = kin::ConfigurationTable::Build(
      sim.path(), robot.geometry.wheel_distance_m, 1e-4, track.start_s_m, 0.5);
  int checked = 0;
  for (size_t k = 0; k < kin.rows().size(); k += 37) {
    const kin::Configuration& c = kin.rows()[k];
    const BodyPose p = sim.body().At(sim.body().SigmaForFront(c.s_front_m));
    ASSERT_NEAR(p.s_front_m, c.s_front_m, 1e-6);
    // Where the rear races past a kink (s_rear jumps between front rows) both tables
    // interpolate; elsewhere they agree to the table resolution.
    EXPECT_NEAR(p.s_rear_m, c.s_rear_m, 2e-5) << "s_front " << c.s_front_m;
    EXPECT_NEAR(p.pitch_rad, c.pitch_rad, 5e-4) << "s_front " << c.s_front_m;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(BodyTable, WheelCentresStayOneWheelDistanceApartAndOnTheOffsetPath) {
  const RobotConfig robot = ShippedRobot();
  Simulator sim(robot, LoadTrack("sim/tracks/iprofile_10.yaml"), SimOptions{});
  for (const BodyPose& p : sim.body().rows()) {
    ASSERT_NEAR((p.p_front - p.p_rear).norm(), robot.geometry.wheel_distance_m, 1e-9);
  }
}

// Table D.1: d_real = d_measured + (2*210 - 300 - 4 r tan(pi/8) + 2 r pi / 4) mm; with the
// true base 210*sqrt(2) = 297 mm instead of the thesis' rounded 300 mm that is 120.4 mm.
TEST(ReferenceTrack, WheelCentrePathIsLongerThanTheHorizontalDistanceAsInTableD1) {
  const RobotConfig robot = ShippedRobot();
  const Track track = LoadTrack("sim/tracks/reference.yaml");
  const kin::OffsetPath path(kin::ProfileFromSpec(track.spec), robot.geometry.wheel_radius_m);
  const double r = robot.geometry.wheel_radius_m;
  const double s0 = track.start_s_m, s1 = track.end_s_m + 0.05;
  const double horizontal = path.Point(s1).x() - path.Point(s0).x();
  const double extra = (s1 - s0) - horizontal;
  const double closed_form =
      2 * 0.210 - 0.210 * std::sqrt(2.0) - 4 * r * std::tan(kPi / 8) + 2 * r * kPi / 4;
  EXPECT_NEAR(extra, closed_form, 1e-6);
  EXPECT_NEAR(extra, 0.117, 0.0035) << "the thesis' 117 mm uses a 300 mm base";
}

TEST(ReferenceTrack, HasThreeEdgesWithRoomForTheSection8Windows) {
  const RobotConfig robot = ShippedRobot();
  const Track track = LoadTrack("sim/tracks/reference.yaml");
  const kin::OffsetPath path(kin::ProfileFromSpec(track.spec), robot.geometry.wheel_radius_m);
  const auto edges = CornerEdges(path, robot.geometry.wheel_distance_m);
  ASSERT_EQ(edges.size(), 3u);
  EXPECT_DOUBLE_EQ(edges[0].begin_s_m, 0.0);
  EXPECT_NEAR(edges[1].end_s_m - edges[1].begin_s_m, robot.geometry.wheel_radius_m * kPi / 2, 1e-9);
  // Flat approach: >= 50 mm baseline + 20 mm margin before the first window, and the
  // trailing wheel must clear the last edge by 20 mm before the end.
  EXPECT_LE(track.start_s_m, edges[0].begin_s_m - kEdgeMargin_m - kBaselineTravel_m - 0.05);
  EXPECT_GE(track.end_s_m, edges[2].end_s_m + kEdgeMargin_m);
  EXPECT_EQ(track.obstacles.size(), 3u);
}

TEST(TrackFile, BadSpecIsRejectedNamingFileKeyAndValue) {
  try {
    ParseTrack("spec: \"concave:45\"\nstart_s_m: -0.2\nend_s_m: 0.1\ndrive_speed_m_s: 0.01\n",
               "bad_track.yaml");
    FAIL() << "accepted concave:45";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad_track.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("spec"), std::string::npos) << what;
    EXPECT_NE(what.find("concave:45"), std::string::npos) << what;
  }
}

TEST(TrackFile, OutOfRangeSpeedAndUnknownKeysAreRejected) {
  const std::string base = "spec: flat\nstart_s_m: -0.2\nend_s_m: 0.1\n";
  try {
    ParseTrack(base + "drive_speed_m_s: -0.01\n", "t.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml: drive_speed_m_s: value -0.01"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ParseTrack(base + "drive_speed_m_s: 0.01\nslope: 90\n", "t.yaml"), ConfigError);
  EXPECT_THROW(ParseTrack(base + "drive_speed_m_s: 0.01\nslope_deg: 270\n", "t.yaml"), ConfigError);
  EXPECT_THROW(
      ParseTrack("spec: flat\nstart_s_m: 0.2\nend_s_m: 0.1\ndrive_speed_m_s: 0.01\n", "t.yaml"),
      ConfigError);
}

TEST(TrackFile, EveryShippedTrackLoads) {
  for (const char* name : {"reference", "concave_90", "concave_135", "convex_270", "iprofile_10",
                           "reference_wall_up", "reference_wall_down", "reference_overhead"}) {
    EXPECT_NO_THROW(LoadTrack(std::string("sim/tracks/") + name + ".yaml")) << name;
  }
}

TEST(RobotFile, BadContactValueIsRejectedNamingFileKeyAndValue) {
  std::ifstream in("config/robot.yaml");
  std::stringstream s;
  s << in.rdbuf();
  std::string yaml = s.str();
  const std::string from = "creep_coefficient_n: 2.0e5";
  ASSERT_NE(yaml.find(from), std::string::npos);
  yaml.replace(yaml.find(from), from.size(), "creep_coefficient_n: -5");
  try {
    ParseRobotConfig(yaml, "bad_robot.yaml");
    FAIL() << "accepted a negative creep coefficient";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(
        e.what(),
        "bad_robot.yaml: contact.creep_coefficient_n: value -5 is out of range (must be > 0)");
  }
}

TEST(Simulator, NonFiniteCommandIsRejectedCountedAndTheDrivesHoldTheirTargets) {
  const RobotConfig robot = ShippedRobot();
  SimOptions o;
  o.sensor_noise = false;
  Simulator sim(robot, FlatTrack(0.0), o);
  const auto targets = EqualTargets(robot, 0.01);
  for (int k = 0; k < 500; ++k) sim.Step(targets);
  const double speed_before = sim.truth().speed_m_s;
  std::array<double, kNumWheels> bad = targets;
  bad[2] = std::nan("");
  for (int k = 0; k < 250; ++k) sim.Step(bad);
  bad[2] = targets[2];
  bad[1] = INFINITY;
  sim.Step(bad);
  EXPECT_EQ(sim.rejected_commands(), 251);
  // The drives kept the last valid targets: the robot goes on at the same speed.
  EXPECT_NEAR(sim.truth().speed_m_s, speed_before, 0.05 * speed_before);
  for (int i = 0; i < kNumWheels; ++i) {
    EXPECT_TRUE(std::isfinite(sim.sensors().current_a[i]));
    EXPECT_NEAR(sim.sensors().velocity_rad_s[i], targets[i], 0.1 * std::abs(targets[i]));
  }
  EXPECT_TRUE(motor_status::Usable(sim.sensors().status[0]));
}

TEST(Simulator, DisabledDrivesHoldZeroSpeed) {
  const RobotConfig robot = ShippedRobot();
  Simulator sim(robot, FlatTrack(90.0), SimOptions{});  // on a wall: gravity pulls down
  for (int k = 0; k < 1000; ++k) sim.Step(EqualTargets(robot, 0.02), false);
  EXPECT_LT(std::abs(sim.truth().speed_m_s), 1e-4);
  EXPECT_FALSE(sim.sensors().status[0] & motor_status::kOperationEnabled);
}

TEST(Simulator, SameSeedSameRunOtherSeedOtherMotors) {
  const RobotConfig robot = ShippedRobot();
  SimOptions o;
  o.seed = 7;
  Simulator a(robot, FlatTrack(0.0), o), b(robot, FlatTrack(0.0), o);
  o.seed = 8;
  Simulator c(robot, FlatTrack(0.0), o);
  for (int k = 0; k < 200; ++k) {
    a.Step(EqualTargets(robot, 0.01));
    b.Step(EqualTargets(robot, 0.01));
    c.Step(EqualTargets(robot, 0.01));
  }
  EXPECT_EQ(a.sensors().current_a, b.sensors().current_a);
  EXPECT_EQ(a.sensors().position_rad, b.sensors().position_rad);
  EXPECT_NE(a.motors()[0].resistance_ohm, c.motors()[0].resistance_ohm);
}

TEST(Simulator, SensorsUseTheMotorSignConventionAndEncoderQuantisation) {
  const RobotConfig robot = ShippedRobot();
  Simulator sim(robot, FlatTrack(0.0), SimOptions{});
  for (int k = 0; k < 500; ++k) sim.Step(EqualTargets(robot, 0.01));
  const double count = 2 * kPi / robot.encoder_counts_per_rev;
  const Truth t = sim.truth();
  for (int i = 0; i < kNumWheels; ++i) {
    const double p = sim.sensors().position_rad[i];
    EXPECT_NEAR(p / count, std::round(p / count), 1e-6);
    EXPECT_NEAR(p, robot.motor_sign[i] * t.motor_angle_rad[i], count);
    EXPECT_GT(robot.motor_sign[i] * sim.sensors().velocity_rad_s[i], 0.0);
  }
}

// Thesis No.2 (Fig. D.1): on a horizontal plate at equal set speeds the four wheel
// torques agree: each motor's mean within its own sample noise of the four-motor mean.
TEST(Validation, FlatGroundEqualSpeedsFourTorquesAgreeWithinNoise) {
  const RobotConfig robot = ShippedRobot();
  Simulator sim(robot, FlatTrack(0.0), SimOptions{});
  const testing::Averages a = testing::RunEqual(&sim, 0.01, 3.0, 3.0);
  double mean = 0;
  for (double t : a.reported_nm) mean += 0.25 * t;
  // Rolling resistance rho * (F_m + m g / 4) * r plus gear and motor losses: positive.
  const double rolling_nm = robot.rolling_resistance *
                            (robot.magnet_force_n + robot.mass_kg * kG / 4) *
                            robot.geometry.wheel_radius_m;
  EXPECT_GT(mean, rolling_nm);
  std::printf("flat: torques %.4f %.4f %.4f %.4f N m (sd %.4f), rolling alone %.4f N m\n",
              a.reported_nm[0], a.reported_nm[1], a.reported_nm[2], a.reported_nm[3],
              a.reported_sd_nm[0], rolling_nm);
  for (int i = 0; i < kNumWheels; ++i) {
    EXPECT_LT(std::abs(a.reported_nm[i] - mean), a.reported_sd_nm[i])
        << "motor " << i << ": " << a.reported_nm[i] << " vs mean " << mean << " (sd "
        << a.reported_sd_nm[i] << ")";
  }
}

// Thesis No.3 (Fig. D.2): driving up a vertical wall needs more torque than driving
// down; in steady state the four wheels' torques differ by the weight's moment:
// sum(up) - sum(down) = 2 m g r sin(90°).
TEST(Validation, VerticalUpMinusDownTorqueIsTheWeightWithinFivePercent) {
  const RobotConfig robot = ShippedRobot();
  Simulator up(robot, FlatTrack(90.0), SimOptions{});
  Simulator down(robot, FlatTrack(-90.0), SimOptions{});
  const testing::Averages u = testing::RunEqual(&up, 0.01, 2.0, 2.0);
  const testing::Averages d = testing::RunEqual(&down, 0.01, 2.0, 2.0);
  double spring_diff = 0, reported_up = 0, reported_down = 0;
  for (int i = 0; i < kNumWheels; ++i) {
    spring_diff += u.spring_nm[i] - d.spring_nm[i];
    reported_up += u.reported_nm[i];
    reported_down += d.reported_nm[i];
  }
  const double expected = 2 * robot.mass_kg * kG * robot.geometry.wheel_radius_m;
  std::printf(
      "up - down: sum of spring torques %.4f N m (2 m g r = %.4f), from currents %.4f N m\n",
      spring_diff, expected, reported_up - reported_down);
  EXPECT_NEAR(spring_diff, expected, 0.05 * expected);
  EXPECT_GT(reported_up, reported_down);
  // From the currents the difference is smaller: back-driven, the gear passes eta^2 of
  // the wheel torque to the current (sim/README.md).
  EXPECT_LT(reported_up - reported_down, spring_diff);
}

TEST(Validation, EnergyBalanceClosesOnAShortWallClimb) {
  const RobotConfig robot = ShippedRobot();
  Simulator sim(robot, FlatTrack(90.0), SimOptions{});
  for (int k = 0; k < 2000; ++k) sim.Step(EqualTargets(robot, 0.01));
  const EnergyBalance e = sim.energy();
  EXPECT_GT(e.gravity_j, 0.0);
  EXPECT_NEAR(e.gravity_j, robot.mass_kg * kG * (sim.truth().s_front_m - (-0.2)), 1e-6);
  EXPECT_LT(std::abs(e.residual_j()), 0.01 * e.in_j)
      << "in " << e.in_j << " loss " << e.loss_j() << " stored " << e.stored_j;
}

// Normal force = magnet + gravity component: m g / 4 per wheel on the floor, minus that
// overhead, nothing on a wall except the moment of the weight about the contacts
// (weight x r / a moved from the front pair to the rear pair when driving up).
TEST(Validation, NormalForcesCarryMagnetsAndGravityOfTheRotatedGround) {
  const RobotConfig robot = ShippedRobot();
  const double quarter = robot.mass_kg * kG / 4;
  const double shift = robot.mass_kg * kG * robot.geometry.wheel_radius_m /
                       robot.geometry.wheel_distance_m / 2;  // per wheel
  struct Case {
    double slope_deg, front_n, rear_n;
  };
  for (const Case& c :
       {Case{0.0, 400 + quarter, 400 + quarter}, Case{180.0, 400 - quarter, 400 - quarter},
        Case{90.0, 400 - shift, 400 + shift}}) {
    Simulator sim(robot, FlatTrack(c.slope_deg), SimOptions{});
    for (int k = 0; k < 500; ++k) sim.Step(EqualTargets(robot, 0.0));
    const Truth t = sim.truth();
    // Traction moments (hold torque r * F at height 0) add at most a few N.
    EXPECT_NEAR(t.normal_force_n[kFrontLeft], c.front_n, 2.0) << c.slope_deg;
    EXPECT_NEAR(t.normal_force_n[kRearRight], c.rear_n, 2.0) << c.slope_deg;
    EXPECT_FALSE(t.detached);
  }
}

TEST(Validation, ARobotHeavierThanItsMagnetsFallsOffOverheadAndSaysSo) {
  RobotConfig robot = ShippedRobot();
  robot.mass_kg = 4 * robot.magnet_force_n / kG * 1.2;  // weight 1.2 x the magnets
  Simulator sim(robot, FlatTrack(180.0), SimOptions{});
  sim.Step(EqualTargets(robot, 0.0));
  EXPECT_TRUE(sim.truth().detached);
  EXPECT_GE(sim.truth().normal_force_n[0], 0.0);
}

TEST(Validation, TurningOnTheSpotYawsAtAboutTheCommandedRate) {
  const RobotConfig robot = ShippedRobot();
  Simulator sim(robot, FlatTrack(0.0), SimOptions{});
  // Left wheels backward, right forward at 10 mm/s: skid-steer turn to the left.
  std::array<double, kNumWheels> t = EqualTargets(robot, 0.01);
  t[kFrontLeft] = -t[kFrontLeft];
  t[kRearLeft] = -t[kRearLeft];
  for (int k = 0; k < 1500; ++k) sim.Step(t);
  const Truth truth = sim.truth();
  // Rigid no-slip estimate: 2 v / (w_f + w_b); lateral skid and slip make it slower.
  const double ideal = 2 * 0.01 / (robot.geometry.w_front_m + robot.geometry.w_rear_m);
  std::printf("turn on the spot: yaw rate %.4f rad/s, rigid no-slip %.4f rad/s\n",
              truth.yaw_rate_rad_s, ideal);
  EXPECT_GT(truth.yaw_rate_rad_s, 0.3 * ideal);
  EXPECT_LT(truth.yaw_rate_rad_s, 1.05 * ideal);
  EXPECT_LT(std::abs(truth.speed_m_s), 0.2 * 0.01);
}

TEST(Measures, EdgePeakAndFightFromSyntheticSamples) {
  std::vector<MeasureSample> samples;
  for (int k = 0; k <= 2000; ++k) {
    MeasureSample s;
    s.time_s = k * 0.01;
    s.s_lead_m = -0.1 + k * 1e-4;
    s.s_trail_m = s.s_lead_m - 0.05;
    s.wheel_torque_nm = {0.2, 0.2, 0.2, 0.2};
    if (std::abs(s.s_lead_m - 0.03) < 1e-9) s.wheel_torque_nm = {0.2, 0.2, 1.2, 1.0};
    samples.push_back(s);
  }
  const auto m = MeasureEdge(samples, {0.0, 0.0});
  ASSERT_TRUE(m.has_value());
  EXPECT_NEAR(m->edge_peak_nm, 1.0, 1e-12);
  EXPECT_EQ(m->peak_motor, 2);
  EXPECT_NEAR(m->fight_nm, 0.45, 1e-12);  // |(0.2 - 1.1) / 2|, baseline 0
  EXPECT_NEAR(m->fight_abs_nm, 0.45, 1e-12);
  // Window: lead from -20 mm until the trail passes +20 mm, i.e. lead at +70 mm.
  EXPECT_NEAR(samples[m->window_begin].s_lead_m, -0.02, 1.5e-4);
  EXPECT_NEAR(samples[m->window_end].s_trail_m, 0.02, 1.5e-4);
  EXPECT_FALSE(MeasureEdge(samples, {0.5, 0.5}).has_value());
  EXPECT_NEAR(Reduction(0.1, 1.0), 0.9, 1e-12);
}

TEST(Measures, SlipByTheTableD1Method) {
  // Table D.1, uncontrolled run 1: 1098 motor revolutions at gear 264, 782 mm real distance.
  const double wheel = 1098 * 2 * kPi / 264;
  const double slip = Slip({wheel, wheel, wheel, wheel}, 0.030, 0.782);
  EXPECT_NEAR(slip, (1098.0 / 264 * 2 * kPi * 30 - 782) / 782, 1e-12);
}

}  // namespace
}  // namespace occ::sim
