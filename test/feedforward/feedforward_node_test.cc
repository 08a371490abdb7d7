// The feedforward node on memq://: what comes in on the plan, wheel-state and obstacle
// channels, and what goes out (set-points and status with the plan's seq/utime).
#include "feedforward/feedforward_node.h"

#include <gtest/gtest.h>

#include <vector>

#include "common/config.h"
#include "common/robot_config.h"
#include "feedforward/feedforward_config.h"
#include "kinematics/configuration.h"
#include "occ/feedforward_status_t.hpp"

namespace occ::ff {
namespace {

class NodeTest : public ::testing::Test {
 protected:
  NodeTest() : lcm_("memq://") {
    FeedforwardConfig cfg;
    cfg.smoothing_s = 0.0;
    node_ = std::make_unique<FeedforwardNode>(lcm_, cfg, channel::kWheelPlan, channel::kWheelFf);
    Subscribe<occ::wheel_speeds_t>(lcm_, channel::kWheelFf, 100,
                                   [this](const occ::wheel_speeds_t& m) { out_.push_back(m); });
    Subscribe<occ::feedforward_status_t>(
        lcm_, channel::kFfStatus, 100,
        [this](const occ::feedforward_status_t& m) { status_.push_back(m); });
  }
  void Drain() {
    while (lcm_.handleTimeout(0) > 0) {
    }
  }
  void Tick(int64_t seq, double angle_front, double angle_rear, double v) {
    occ::wheel_state_t st{};
    st.seq = seq;
    st.utime = 1000000 + 2000 * seq;
    for (int i = 0; i < 4; ++i) {
      st.angle_rad[i] = IsFront(i) ? angle_front : angle_rear;
      st.valid[i] = true;
    }
    lcm_.publish(channel::kWheelState, &st);
    Drain();
    occ::wheel_speeds_t plan{};
    plan.seq = seq;
    plan.utime = st.utime;
    plan.stage = "plan";
    plan.enable = true;
    for (double& s : plan.speed_m_s) s = v;
    lcm_.publish(channel::kWheelPlan, &plan);
    Drain();
  }
  // revises_seq >= 0: a correction (or, kind "cancel", a withdrawal) of that seq.
  void Announce(const std::string& kind, double gamma_deg, double distance_m, int64_t seq = 0,
                int64_t revises_seq = -1) {
    occ::obstacle_t o{};
    o.seq = seq;
    o.tick_seq = -1;
    o.source = "node test";
    o.kind = kind;
    o.gamma_deg = gamma_deg;
    o.distance_m = distance_m;
    o.direction = 1;
    o.revises = revises_seq >= 0;
    o.revises_seq = revises_seq;
    lcm_.publish(channel::kObstacle, &o);
    Drain();
  }

  lcm::LCM lcm_;
  std::unique_ptr<FeedforwardNode> node_;
  std::vector<occ::wheel_speeds_t> out_;
  std::vector<occ::feedforward_status_t> status_;
};

TEST_F(NodeTest, PassesThePlanThroughWithItsTickUntilAnAnnouncement) {
  ASSERT_TRUE(lcm_.good());
  Tick(7, 0.0, 0.0, 0.01);
  ASSERT_EQ(out_.size(), 1u);
  ASSERT_EQ(status_.size(), 1u);
  EXPECT_EQ(out_[0].seq, 7);
  EXPECT_EQ(out_[0].utime, 1000000 + 2000 * 7);
  EXPECT_EQ(out_[0].stage, "feedforward");
  EXPECT_EQ(out_[0].speed_m_s[2], 0.01);
  EXPECT_TRUE(out_[0].enable);
  EXPECT_FALSE(status_[0].active);
  EXPECT_EQ(status_[0].seq, 7);
  EXPECT_TRUE(node_->counters().ready);
}

TEST_F(NodeTest, AnnouncedConcaveEdgeSlowsTheRearPairAtTheKink) {
  Announce("concave", 90, 0.0);  // the front wheel is at the kink now
  Tick(1, 0.0, 0.0, 0.01);
  ASSERT_EQ(status_.size(), 1u);
  EXPECT_TRUE(status_[0].active);
  EXPECT_EQ(status_[0].mode, "exact");
  EXPECT_NEAR(out_[0].speed_m_s[0], 0.01, 1e-15);          // front leads
  EXPECT_NEAR(out_[0].speed_m_s[3], 0.375 * 0.01, 1e-12);  // rear at r / (a + r)
  EXPECT_NEAR(status_[0].q_motor, 0.375, 1e-12);
}

TEST_F(NodeTest, BadAnnouncementIsCountedAndThePlanPassesThrough) {
  Announce("concave", 45, 0.1);
  Tick(1, 0.0, 0.0, 0.01);  // announcements take effect with the plan of their tick
  EXPECT_EQ(node_->counters().rejected, 1);
  EXPECT_FALSE(status_.back().active);
  EXPECT_EQ(out_.back().speed_m_s[3], 0.01);
}

TEST_F(NodeTest, CancelAndCorrectionOfTheActiveAnnouncementAreTakenOthersCounted) {
  Announce("concave", 90, 0.0, 5);
  Tick(1, 0.0, 0.0, 0.01);
  ASSERT_TRUE(status_.back().active);
  Announce("cancel", 0, 0, 6, 7);  // names no active announcement
  Tick(2, 0.0, 0.0, 0.01);
  EXPECT_EQ(node_->counters().rejected, 1);
  EXPECT_TRUE(status_.back().active);
  EXPECT_NEAR(out_.back().speed_m_s[3], 0.375 * 0.01, 1e-12);
  Announce("concave", 90, 0.02, 8, 5);  // the edge is 20 mm on after all
  Tick(3, 0.0, 0.0, 0.01);
  EXPECT_EQ(status_.back().phase, "corrected");
  EXPECT_NEAR(status_.back().s_front_m, -0.02, 1e-9);
  Tick(4, 0.0, 0.0, 0.01);
  EXPECT_EQ(status_.back().phase, "approach");
  Announce("cancel", 0, 0, 9, 5);  // the original seq names the corrected crossing too
  Tick(5, 0.0, 0.0, 0.01);
  EXPECT_EQ(status_.back().phase, "cancelled");  // smoothing 0 here: back at once
  EXPECT_FALSE(status_.back().active);
  EXPECT_EQ(out_.back().speed_m_s[3], 0.01);
  Tick(6, 0.0, 0.0, 0.01);
  EXPECT_EQ(status_.back().phase, "idle");
  Announce("cancel", 0, 0, 10, 5);  // nothing active any more
  Tick(7, 0.0, 0.0, 0.01);
  EXPECT_EQ(node_->counters().rejected, 2);
}

TEST_F(NodeTest, ScriptedConvexCrossingOverMemqCommandsTheMotorRatioEveryTick) {
  // Encoders generated from the kinematics: front at s, motor angles from the table.
  const auto table = kin::ConfigurationTable::Build(
      kin::OffsetPath(kin::ProfileFromSpec("convex:270"), 0.030), 0.050, 1e-4);
  Announce("convex", 270, 0.005);
  const double v = 0.01;
  int64_t seq = 0;
  for (double s = -0.005; s < table.rows().back().s_front_m + 0.005; s += v * 0.002) {
    const kin::Configuration c = table.At(s);
    ++seq;
    occ::wheel_state_t st{};
    st.seq = seq;
    st.utime = 1000000 + 2000 * seq;
    for (int i = 0; i < 4; ++i) {
      st.angle_rad[i] = IsFront(i) ? c.motor_front_rad : c.motor_rear_rad;
      st.valid[i] = true;
    }
    lcm_.publish(channel::kWheelState, &st);
    Drain();
    occ::wheel_speeds_t plan{};
    plan.seq = seq;
    plan.utime = st.utime;
    plan.enable = true;
    for (double& x : plan.speed_m_s) x = v;
    lcm_.publish(channel::kWheelPlan, &plan);
    Drain();
    ASSERT_EQ(out_.back().seq, seq);
    ASSERT_EQ(status_.back().seq, seq);
    if (!status_.back().active) continue;
    const auto& o = out_.back().speed_m_s;
    for (double x : o) ASSERT_LE(x, v * (1 + 1e-12));
    const double q = c.q_motor;
    const double err = q <= 1 ? std::abs(o[3] / o[0] - q) : std::abs(o[0] / o[3] - 1 / q);
    ASSERT_LE(err, 1e-6) << "s " << s;
  }
  EXPECT_FALSE(status_.back().active);  // done once the rear passed the arc
  EXPECT_EQ(node_->counters().rejected, 0);
}

// Not wedged by one forged time: dt comes from consecutive plan utimes (common/tick_clock.h)
// and each plan takes the wheel state of its own tick. The forged plan repeats the seq of the
// real one after it, which the join takes for a restarted tick source (common/tick_join.h):
// that real plan is handed over with the next one.
TEST_F(NodeTest, ForgedFarFuturePlanMidCrossingCostsOnlyItsOwnOutput) {
  const auto table = kin::ConfigurationTable::Build(
      kin::OffsetPath(kin::ProfileFromSpec("convex:270"), 0.030), 0.050, 1e-4);
  Announce("convex", 270, 0.005);
  const double v = 0.01;
  const int64_t hour_us = 3600000000;
  std::vector<double> q_motor{0.0};  // by seq
  auto plan = [&](int64_t seq, int64_t utime, double speed) {
    occ::wheel_speeds_t p{};
    p.seq = seq;
    p.utime = utime;
    p.enable = true;
    for (double& x : p.speed_m_s) x = speed;
    lcm_.publish(channel::kWheelPlan, &p);
    Drain();
  };
  for (double s = -0.005; s < table.rows().back().s_front_m + 0.005; s += v * 0.002) {
    const kin::Configuration c = table.At(s);
    const int64_t seq = static_cast<int64_t>(q_motor.size());
    q_motor.push_back(c.q_motor);
    const int64_t utime = 1000000 + 2000 * seq;
    if (seq == 400) plan(seq, utime + hour_us, -0.05);  // forged, mid-crossing
    occ::wheel_state_t st{};
    st.seq = seq;
    st.utime = utime;
    for (int i = 0; i < 4; ++i) {
      st.angle_rad[i] = IsFront(i) ? c.motor_front_rad : c.motor_rear_rad;
      st.valid[i] = true;
    }
    lcm_.publish(channel::kWheelState, &st);
    Drain();
    plan(seq, utime, v);
  }
  const int64_t last = static_cast<int64_t>(q_motor.size()) - 1;
  ASSERT_EQ(out_.size(), static_cast<size_t>(last) + 1);  // every real plan, and the forged
  int64_t seq = 0;
  int active_before = 0, active_after = 0;  // real plans of the crossing, around the forged one
  for (size_t j = 0; j < out_.size(); ++j) {
    if (out_[j].utime > hour_us) {
      EXPECT_EQ(status_[j].seq, 400);
      continue;
    }
    ASSERT_EQ(out_[j].seq, ++seq);  // in order, none lost
    ASSERT_EQ(out_[j].utime, 1000000 + 2000 * seq);
    if (!status_[j].active) continue;
    ++(seq < 400 ? active_before : active_after);
    const auto& o = out_[j].speed_m_s;
    for (double x : o) ASSERT_LE(x, v * (1 + 1e-12));
    const double q = q_motor[seq];
    const double err = q <= 1 ? std::abs(o[3] / o[0] - q) : std::abs(o[0] / o[3] - 1 / q);
    ASSERT_LE(err, 1e-6) << "seq " << seq;
  }
  EXPECT_EQ(seq, last);
  EXPECT_GT(active_before, 50);
  EXPECT_GT(active_after, 50);
  // The forged plan found no wheel state within the timeout of its time: passed through,
  // counted stale.
  EXPECT_EQ(node_->counters().stale, 1);
  EXPECT_EQ(node_->counters().rejected, 0);
}

TEST(FeedforwardConfig, ShippedFileLoads) {
  const RobotConfig robot = LoadRobotConfig("config/robot.yaml");
  const FeedforwardConfig c = LoadConfig("config/feedforward.yaml", robot);
  EXPECT_EQ(c.mode, Mode::kExact);
  EXPECT_EQ(c.wheel_radius_m, robot.geometry.wheel_radius_m);
  EXPECT_NEAR(c.smoothing_s, 0.010, 1e-12);
}

TEST(FeedforwardConfig, BadValuesNameTheKey) {
  const RobotConfig robot;
  const struct {
    const char* yaml;
    const char* key;
  } cases[] = {{"cam: {gain_per_s: -1}", "cam.gain_per_s"},
               {"mode: fast", "mode"},
               {"smoothing: {duration_ms: 1000}", "smoothing.duration_ms"},
               {"limits: {thesis_max_ratio: 0.5}", "limits.thesis_max_ratio"},
               {"camm: {gain_per_s: 1}", "camm"}};
  for (const auto& c : cases) {
    try {
      ParseConfig(c.yaml, "test.yaml", robot);
      ADD_FAILURE() << c.yaml << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(c.key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace occ::ff
