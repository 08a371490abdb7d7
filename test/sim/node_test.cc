// The simulator node on memq:// (in-process LCM): lockstep answers, motor-state stream,
// ground truth, obstacle announcements and rejection of non-finite and forged commands.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "common/motor_status.h"
#include "occ/estop_t.hpp"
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
  // Operator e-stop messages to send before answering these ticks: (tick, source, engaged).
  std::vector<std::tuple<int64_t, std::string, bool>> estops;
  std::vector<std::pair<int32_t, double>> seen;  // per tick: status[0], velocity[0]
  int64_t silent_from = -1;  // from this tick on, no more commands (the stack died)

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
    seen.emplace_back(m.status[0], m.velocity_rad_s[0]);
    for (const auto& [at, source, engaged] : estops) {
      if (m.seq != at) continue;
      occ::estop_t e{};
      e.source = source;
      e.engaged = engaged;
      lcm->publish(channel::kEstop, &e);
    }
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
    if (silent_from < 0 || m.seq < silent_from) lcm->publish(channel::kMotorCmd, &c);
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

// The operator's e-stop in the simulator, as in the bridge: from the next tick the drives
// report kEstop and not Operation Enabled and hold zero speed, whatever the commands; a
// release from another source is refused; the holder's release lets them follow again.
TEST(SimNode, EstopHoldsTheDrivesUntilItsSourceReleasesIt) {
  lcm::LCM lcm("memq://");
  const RobotConfig robot = testing::ShippedRobot();
  const Track track = LoadTrack("sim/tracks/flat.yaml");
  SimOptions so;
  Simulator sim(robot, track, so);
  SimNodeOptions no;
  no.mode = Mode::kLockstep;
  no.duration_s = 1.5;
  no.announce_obstacles = false;
  SimNode node(&lcm, &sim, no);
  Responder r(&lcm, robot);
  const int64_t per_s = std::llround(1.0 / so.tick_s);
  const int64_t on = per_s / 2, foreign = on + per_s / 4, off = per_s;
  r.estops = {{on, "cli", true}, {foreign, "keyboard", false}, {off, "cli", false}};
  r.Attach();
  std::atomic<bool> stop{false};
  EXPECT_EQ(node.Run(stop), 0);
  ASSERT_GT(static_cast<int64_t>(r.seen.size()), off + per_s / 4);
  const double moving = r.seen[on].second;
  ASSERT_GT(std::fabs(moving), 1.0) << "driving before the e-stop";
  for (int64_t k = on + 1; k <= off; ++k) {
    ASSERT_TRUE(r.seen[k].first & motor_status::kEstop) << "tick " << k;
    ASSERT_FALSE(motor_status::Usable(r.seen[k].first)) << "tick " << k;
  }
  EXPECT_LT(std::fabs(r.seen[off].second), 0.05 * std::fabs(moving)) << "held at zero";
  const auto& after = r.seen[off + per_s / 4];
  EXPECT_FALSE(after.first & motor_status::kEstop);
  EXPECT_TRUE(motor_status::Usable(after.first));
  EXPECT_NEAR(after.second, moving, 0.05 * std::fabs(moving)) << "follows again";
}

// Realtime: when the commands stop, the simulated drives' targets go to zero after the
// watchdog (20 ms), as the motor bridge makes the real ones, and the robot stops; the
// ticks say kCommandStale.
TEST(SimNode, RealtimeWatchdogStopsTheDrivesWhenCommandsStop) {
  lcm::LCM lcm("memq://");
  const RobotConfig robot = testing::ShippedRobot();
  const Track track = LoadTrack("sim/tracks/flat.yaml");
  SimOptions so;
  Simulator sim(robot, track, so);
  SimNodeOptions no;
  no.mode = Mode::kRealtime;
  no.duration_s = 0.8;
  no.announce_obstacles = false;
  SimNode node(&lcm, &sim, no);
  Responder r(&lcm, robot);
  const int64_t per_s = std::llround(1.0 / so.tick_s);
  r.silent_from = per_s / 2;
  r.Attach();
  std::atomic<bool> stop{false};
  EXPECT_EQ(node.Run(stop), 0);
  ASSERT_GT(static_cast<int64_t>(r.seen.size()), r.silent_from + per_s / 10);
  const double moving = r.seen[r.silent_from].second;
  ASSERT_GT(std::fabs(moving), 1.0);
  const int64_t watchdog = std::llround(0.020 / so.tick_s);
  EXPECT_FALSE(r.seen[r.silent_from + watchdog - 1].first & motor_status::kCommandStale);
  EXPECT_TRUE(r.seen[r.silent_from + watchdog + 2].first & motor_status::kCommandStale);
  // Standstill (5 % of the speed) within 100 ms of the last command.
  EXPECT_LT(std::fabs(r.seen[r.silent_from + per_s / 10].second), 0.05 * std::fabs(moving));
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
