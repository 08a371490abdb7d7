// The simulator node on memq:// (in-process LCM): lockstep answers, motor-state stream,
// ground truth, obstacle announcements and rejection of non-finite and forged commands.
#include <gtest/gtest.h>

#include <cmath>

#include "occ/obstacle_t.hpp"
#include "sim/node/sim_node.h"
#include "sim_test_util.h"

namespace occ::sim {
namespace {

struct Responder {
  Responder(lcm::LCM* l, const RobotConfig& r) : lcm(l), robot(r) {}
  lcm::LCM* lcm;
  RobotConfig robot;
  int64_t states = 0, truths = 0, last_seq = -1, out_of_order = 0;
  std::vector<occ::obstacle_t> obstacles;
  bool poison = false;    // answer with a NaN speed
  int64_t forge_at = -1;  // before answering this tick, send a command for a far-future tick

  void Attach() {
    Subscribe<occ::motor_state_t>(*lcm, channel::kMotorState, 100,
                                  [this](const occ::motor_state_t& m) { OnState(m); });
    Subscribe<occ::sim_truth_t>(*lcm, channel::kSimTruth, 100,
                                [this](const occ::sim_truth_t&) { ++truths; });
    Subscribe<occ::obstacle_t>(*lcm, channel::kObstacle, 100,
                               [this](const occ::obstacle_t& o) { obstacles.push_back(o); });
  }
  void OnState(const occ::motor_state_t& m) {
    ++states;
    if (m.seq != last_seq + 1) ++out_of_order;
    last_seq = m.seq;
    occ::motor_cmd_t c;
    c.utime = m.utime;
    c.seq = m.seq;
    const auto t = EqualTargets(robot, 0.01);
    for (int i = 0; i < 4; ++i) c.velocity_rad_s[i] = t[i];
    if (poison && m.seq % 2 == 1) c.velocity_rad_s[1] = std::nan("");
    c.enable = true;
    if (m.seq == forge_at) {
      occ::motor_cmd_t forged = c;
      forged.seq = m.seq + 1000000000;
      for (double& v : forged.velocity_rad_s) v = -v;  // backwards
      lcm->publish(channel::kMotorCmd, &forged);
    }
    lcm->publish(channel::kMotorCmd, &c);
  }
};

TEST(SimNode, LockstepAnswersEveryTickAndAnnouncesTheTracksObstacle) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  const RobotConfig robot = testing::ShippedRobot();
  const Track track = LoadTrack("sim/tracks/concave_135.yaml");
  SimOptions so;
  Simulator sim(robot, track, so);
  SimNodeOptions no;
  no.mode = Mode::kLockstep;
  no.duration_s = 6.0;  // the front must travel 50 mm to the announcement point
  no.track_name = "concave_135.yaml";
  SimNode node(&lcm, &sim, no);
  Responder r(&lcm, robot);
  r.Attach();
  std::atomic<bool> stop{false};
  EXPECT_EQ(node.Run(stop), 0);
  const int64_t ticks = std::llround(6.0 / so.tick_s);
  EXPECT_EQ(node.counters().received, ticks);
  while (lcm.handleTimeout(0) > 0) {  // the last state is still queued
  }
  EXPECT_EQ(node.timeouts(), 0);
  EXPECT_EQ(r.states, ticks + 1);
  EXPECT_EQ(r.truths, ticks + 1);
  EXPECT_EQ(r.out_of_order, 0);
  EXPECT_GT(sim.truth().s_front_m, track.start_s_m + 0.05);
  ASSERT_EQ(r.obstacles.size(), 1u);
  EXPECT_EQ(r.obstacles[0].kind, "concave");
  EXPECT_DOUBLE_EQ(r.obstacles[0].gamma_deg, 135.0);
  EXPECT_EQ(r.obstacles[0].source, "track:concave_135.yaml");
  EXPECT_NEAR(r.obstacles[0].distance_m, 0.10, 1e-3);
  EXPECT_EQ(r.obstacles[0].direction, 1);
}

TEST(SimNode, NonFiniteCommandsAreRejectedCountedAndTheTickGoesOn) {
  lcm::LCM lcm("memq://");
  const RobotConfig robot = testing::ShippedRobot();
  Simulator sim(robot, testing::FlatTrack(0.0), SimOptions{});
  SimNodeOptions no;
  no.mode = Mode::kLockstep;
  no.duration_s = 1.0;
  SimNode node(&lcm, &sim, no);
  Responder r(&lcm, robot);
  r.poison = true;
  r.Attach();
  std::atomic<bool> stop{false};
  node.Run(stop);
  EXPECT_EQ(node.timeouts(), 0);
  EXPECT_EQ(node.counters().rejected, 250);  // every odd tick of 500
  EXPECT_GT(sim.truth().speed_m_s, 0.005);   // the drives kept the valid targets
}

TEST(SimNode, ForgedCommandForAFarFutureTickIsRejectedAndTheLockstepGoesOn) {
  lcm::LCM lcm("memq://");
  const RobotConfig robot = testing::ShippedRobot();
  Simulator sim(robot, testing::FlatTrack(0.0), SimOptions{});
  SimNodeOptions no;
  no.mode = Mode::kLockstep;
  no.duration_s = 1.0;
  SimNode node(&lcm, &sim, no);
  Responder r(&lcm, robot);
  r.forge_at = 100;
  r.Attach();
  std::atomic<bool> stop{false};
  node.Run(stop);
  // Taken, its seq would have ended every wait: the simulator would have run the remaining
  // ticks backwards without reading another command.
  EXPECT_EQ(node.counters().rejected, 1);
  EXPECT_EQ(node.counters().received, 501);  // 500 answers and the forged one
  while (lcm.handleTimeout(0) > 0) {         // the last state is still queued
  }
  EXPECT_EQ(node.timeouts(), 0);
  EXPECT_EQ(r.out_of_order, 0);
  EXPECT_GT(sim.truth().speed_m_s, 0.005);  // driven forward by the real answers
}

TEST(SimNode, LockstepTimeoutIsCountedAndKeepsTheLastCommand) {
  lcm::LCM lcm("memq://");
  const RobotConfig robot = testing::ShippedRobot();
  Simulator sim(robot, testing::FlatTrack(0.0), SimOptions{});
  SimNodeOptions no;
  no.mode = Mode::kLockstep;
  no.duration_s = 0.01;
  no.lockstep_timeout = std::chrono::milliseconds(2);
  SimNode node(&lcm, &sim, no);  // nobody answers
  std::atomic<bool> stop{false};
  node.Run(stop);
  EXPECT_EQ(node.timeouts(), 5);
  EXPECT_NEAR(sim.time_s(), 0.01, 1e-9);
}

}  // namespace
}  // namespace occ::sim
