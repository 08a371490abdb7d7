// occ_sim_equal_drive: the "uncontrolled" command source of the thesis' reference runs,
// as a separate process: answers every OCC_MOTOR_STATE with equal set speeds (same seq),
// records the reported wheel torques beside the ground truth and prints the §8 measures
// per edge when the simulator reports it has finished.
//
//   OCC_MOTOR_STATE, OCC_SIM_TRUTH, OCC_HEALTH --> [this] --> OCC_MOTOR_CMD, stdout, CSV
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <map>

#include "common/node.h"
#include "occ/health_t.hpp"
#include "occ/motor_cmd_t.hpp"
#include "occ/motor_state_t.hpp"
#include "occ/sim_truth_t.hpp"
#include "sim/physics/measures.h"
#include "sim/physics/run.h"

int main(int argc, char** argv) {
  CLI::App app{"equal-speed command source for simulator runs"};
  std::string url, track_file = "sim/tracks/reference.yaml", robot_file = "config/robot.yaml";
  std::string csv;
  int idle_timeout_ms = 5000;
  app.add_option("--lcm-url", url, "LCM URL");
  app.add_option("--track", track_file, "track file (for the speed and the edges)");
  app.add_option("--robot", robot_file, "robot file");
  app.add_option("--csv", csv, "write time, s_front, s_rear, four torques, four spring torques");
  app.add_option("--idle-timeout-ms", idle_timeout_ms, "give up after this long without a state");
  CLI11_PARSE(app, argc, argv);
  const occ::RobotConfig robot = occ::LoadRobotConfig(robot_file);
  const occ::sim::Track track = occ::sim::LoadTrack(track_file);
  const auto targets = occ::sim::EqualTargets(robot, track.drive_speed_m_s);
  lcm::LCM lcm(occ::ResolveLcmUrl(url));
  if (!lcm.good()) return 1;
  std::map<int64_t, occ::sim::MeasureSample> pending;  // by seq, until the truth arrives
  std::vector<occ::sim::MeasureSample> samples;
  std::vector<std::array<double, 4>> springs;
  bool finished = false;
  int64_t states = 0;
  double sim_time_s = 0;
  occ::Subscribe<occ::motor_state_t>(
      lcm, occ::channel::kMotorState, 1000, [&](const occ::motor_state_t& m) {
        ++states;
        occ::motor_cmd_t c;
        c.utime = m.utime;
        c.seq = m.seq;
        for (int i = 0; i < 4; ++i) c.velocity_rad_s[i] = targets[i];
        c.enable = true;
        lcm.publish(occ::channel::kMotorCmd, &c);
        occ::sim::MeasureSample s;
        s.time_s = m.utime * 1e-6;
        sim_time_s = s.time_s;
        for (int i = 0; i < 4; ++i) {
          s.wheel_torque_nm[i] = occ::sim::WheelTorqueFromCurrent(robot, i, m.current_a[i]);
        }
        pending[m.seq] = s;
      });
  occ::Subscribe<occ::sim_truth_t>(
      lcm, occ::channel::kSimTruth, 1000, [&](const occ::sim_truth_t& t) {
        auto it = pending.find(t.seq);
        if (it == pending.end()) return;
        it->second.s_lead_m = t.s_front_m;
        it->second.s_trail_m = t.s_rear_m;
        samples.push_back(it->second);
        springs.push_back({t.spring_torque_nm[0], t.spring_torque_nm[1], t.spring_torque_nm[2],
                           t.spring_torque_nm[3]});
        pending.erase(it);
      });
  occ::Subscribe<occ::health_t>(lcm, occ::channel::kHealth, 100, [&](const occ::health_t& h) {
    if (h.node == "sim" && h.state == "finished") finished = true;
  });
  const int64_t wall0 = occ::MonotonicUs();
  int64_t last_activity = wall0;
  while (!finished) {
    if (lcm.handleTimeout(100) > 0) {
      last_activity = occ::MonotonicUs();
    } else if (occ::MonotonicUs() - last_activity > idle_timeout_ms * 1000LL) {
      std::fprintf(stderr, "occ_sim_equal_drive: no messages for %d ms\n", idle_timeout_ms);
      return 1;
    }
  }
  const double wall_s = (occ::MonotonicUs() - wall0) * 1e-6;
  std::printf("%lld motor states, %.2f s simulated in %.2f s wall (%.1fx real time, lockstep)\n",
              static_cast<long long>(states), sim_time_s, wall_s, sim_time_s / wall_s);
  const occ::kin::OffsetPath path(occ::kin::ProfileFromSpec(track.spec),
                                  robot.geometry.wheel_radius_m);
  int covered = 0;
  const auto edges = occ::sim::CornerEdges(path, robot.geometry.wheel_distance_m);
  for (size_t e = 0; e < edges.size(); ++e) {
    const auto m = occ::sim::MeasureEdge(samples, {edges[e].begin_s_m, edges[e].end_s_m});
    if (!m) continue;
    ++covered;
    double spring_peak = 0;
    for (size_t k = m->window_begin; k < m->window_end; ++k) {
      for (double x : springs[k]) spring_peak = std::max(spring_peak, std::abs(x));
    }
    std::printf(
        "edge %zu at s = %.1f mm: peak |wheel torque| %.3f N m (motor %d), edge peak %.3f "
        "N m, fight %.3f N m, peak |spring torque| %.3f N m, t = %.1f-%.1f s\n",
        e, edges[e].begin_s_m * 1e3, m->peak_abs_nm, m->peak_motor, m->edge_peak_nm, m->fight_nm,
        spring_peak, m->window_begin_time_s, m->window_end_time_s);
  }
  if (!csv.empty()) {
    std::ofstream f(csv);
    f << "time_s,s_front_m,s_rear_m,tau_fl,tau_fr,tau_rr,tau_rl,spring_fl,spring_fr,spring_rr,"
         "spring_rl\n";
    for (size_t k = 0; k < samples.size(); ++k) {
      f << samples[k].time_s << ',' << samples[k].s_lead_m << ',' << samples[k].s_trail_m;
      for (double x : samples[k].wheel_torque_nm) f << ',' << x;
      for (double x : springs[k]) f << ',' << x;
      f << '\n';
    }
  }
  return covered == static_cast<int>(edges.size()) ? 0 : 1;
}
