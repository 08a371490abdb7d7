// Mission files: segment timing, distance/angle segments, obstacles, validation.
#include "teleop/mission.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/config.h"
#include "teleop/mission_runner.h"

namespace occ::teleop {
namespace {

const char* kMission =
    "name: t\n"
    "segments:\n"
    "  - {linear_speed_m_s: 0.02, distance_m: 0.3}\n"
    "  - {angular_speed_rad_s: 0.2, angle_deg: 90}\n"
    "  - {duration_s: 2.0}\n"
    "obstacles:\n"
    "  - {at_s: 5.0, kind: convex, gamma_deg: 270, distance_m: 0.1}\n"
    "  - {at_s: 1.0, kind: concave, gamma_deg: 135, distance_m: 0.05, direction: -1}\n";

TEST(Mission, DistanceAndAngleSegmentsGetTheirDurationsFromTheSpeeds) {
  const Mission m = ParseMission(kMission, "m.yaml");
  ASSERT_EQ(m.segments.size(), 3u);
  EXPECT_DOUBLE_EQ(m.segments[0].duration_s, 15.0);
  EXPECT_NEAR(m.segments[1].duration_s, M_PI / 2.0 / 0.2, 1e-12);
  EXPECT_NEAR(m.duration_s(), 15.0 + M_PI / 0.4 + 2.0, 1e-12);
}

TEST(Mission, SamplesFollowSegmentsWithHalfOpenBoundaries) {
  const Mission m = ParseMission(kMission, "m.yaml");
  EXPECT_DOUBLE_EQ(SampleMission(m, 0.0).linear_speed_m_s, 0.02);
  EXPECT_DOUBLE_EQ(SampleMission(m, 14.999).linear_speed_m_s, 0.02);
  const MissionSample turn = SampleMission(m, 15.0);
  EXPECT_EQ(turn.segment, 1);
  EXPECT_EQ(turn.linear_speed_m_s, 0.0);
  EXPECT_DOUBLE_EQ(turn.angular_speed_rad_s, 0.2);
  EXPECT_TRUE(turn.deadman);
  const MissionSample done = SampleMission(m, m.duration_s());
  EXPECT_TRUE(done.finished);
  EXPECT_FALSE(done.deadman);
  EXPECT_EQ(done.linear_speed_m_s, 0.0);
}

TEST(Mission, RampSegmentInterpolatesTheLinearSpeed) {
  const Mission m = ParseMission(
      "segments:\n"
      "  - {duration_s: 1.0}\n"
      "  - {linear_speed_m_s: 0.01, linear_speed_end_m_s: -0.03, duration_s: 4.0}\n",
      "ramp.yaml");
  EXPECT_DOUBLE_EQ(SampleMission(m, 0.5).linear_speed_m_s, 0.0);
  EXPECT_DOUBLE_EQ(SampleMission(m, 1.0).linear_speed_m_s, 0.01);
  EXPECT_NEAR(SampleMission(m, 3.0).linear_speed_m_s, -0.01, 1e-12);
  EXPECT_NEAR(SampleMission(m, 4.999).linear_speed_m_s, 0.01 - 0.04 * 3.999 / 4.0, 1e-12);
  try {
    ParseMission(
        "segments:\n  - {linear_speed_m_s: 0.01, linear_speed_end_m_s: 0.02, distance_m: 1}\n",
        "bad.yaml");
    FAIL() << "a ramp without duration_s was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("linear_speed_end_m_s"), std::string::npos) << e.what();
  }
}

TEST(Mission, ReleasedDeadmanSegmentCommandsZero) {
  const Mission m = ParseMission(
      "segments:\n  - {linear_speed_m_s: 0.02, duration_s: 1, deadman: false}\n", "m.yaml");
  const MissionSample s = SampleMission(m, 0.5);
  EXPECT_FALSE(s.deadman);
  EXPECT_EQ(s.linear_speed_m_s, 0.0);
}

TEST(Mission, ObstaclesAreSortedAndAnnouncedOnceEach) {
  const Mission m = ParseMission(kMission, "m.yaml");
  ObstacleScheduler sched(m);
  EXPECT_TRUE(sched.Due(0.5).empty());
  const auto first = sched.Due(1.0);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].kind, "concave");
  EXPECT_EQ(first[0].direction, -1);
  EXPECT_EQ(first[0].source, "mission:m.yaml");
  EXPECT_TRUE(sched.Due(1.5).empty());
  EXPECT_EQ(sched.Due(100.0).size(), 1u);
  EXPECT_TRUE(sched.Due(200.0).empty());
}

TEST(MissionRunner, MissionTimeStartsAtTheFirstClockValueAndEndsAfterTheHold) {
  const Mission m = ParseMission(kMission, "m.yaml");
  MissionRunner r(m);
  const int64_t t0 = 987654321;  // the tick clock does not start at zero
  EXPECT_EQ(r.Advance(t0).t_s, 0.0);
  EXPECT_EQ(r.Advance(t0 + 15000000).sample.segment, 1);
  const int64_t end_us = t0 + static_cast<int64_t>(1e6 * (m.duration_s() + m.end_hold_s));
  EXPECT_FALSE(r.Advance(end_us - 2000).done);
  EXPECT_TRUE(r.Advance(end_us + 1).done);
}

void ExpectRejected(const std::string& yaml, const std::string& key) {
  try {
    ParseMission(yaml, "m.yaml");
    ADD_FAILURE() << "accepted: " << yaml;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("m.yaml: " + key), std::string::npos) << e.what();
  }
}

TEST(Mission, BadMissionsAreRejectedNamingTheKey) {
  ExpectRejected("segments:\n  - {linear_speed_m_s: 0.02}\n", "segments[0].duration_s");
  ExpectRejected("segments:\n  - {duration_s: 1, distance_m: 1}\n", "segments[0].duration_s");
  ExpectRejected("segments:\n  - {distance_m: 0.3}\n", "segments[0].distance_m");
  ExpectRejected("segments:\n  - {duration_s: -1}\n", "segments[0].duration_s");
  ExpectRejected("segments:\n  - {duration_s: 1, linear_speed_m_s: .nan}\n",
                 "segments[0].linear_speed_m_s");
  ExpectRejected("segments:\n  - {duration_s: 1, speed: 1}\n", "segments[0].speed");
  ExpectRejected("segments: []\n", "segments");
  ExpectRejected(
      "segments:\n  - {duration_s: 1}\nobstacles:\n  - {at_s: 0, kind: corner, distance_m: 0}\n",
      "obstacles[0].kind");
  ExpectRejected(
      "segments:\n  - {duration_s: 1}\nobstacles:\n  - {at_s: 0, kind: concave, distance_m: 0}\n",
      "obstacles[0].gamma_deg");
}

TEST(Mission, EveryShippedMissionLoads) {
  for (const char* f :
       {"config/missions/straight_turn_stop.yaml", "config/missions/t31_no1_speed_output.yaml",
        "config/missions/t31_no2_torque_flat.yaml", "config/missions/t31_no3_gravity.yaml",
        "config/missions/t31_no4_curves.yaml", "config/missions/t31_no5_obstacles.yaml",
        "config/missions/t32_reference_track.yaml", "config/missions/t32_concave_90.yaml",
        "config/missions/t32_concave_135.yaml", "config/missions/t32_convex_270.yaml",
        "config/missions/t32_iprofile_10mm.yaml", "config/missions/reference_track.yaml"}) {
    SCOPED_TRACE(f);
    const Mission m = LoadMission(f);
    EXPECT_GT(m.duration_s(), 0.0);
    // The last segment brings the robot to rest.
    EXPECT_EQ(m.segments.back().linear_speed_m_s, 0.0);
    EXPECT_EQ(m.segments.back().angular_speed_rad_s, 0.0);
  }
}

}  // namespace
}  // namespace occ::teleop
