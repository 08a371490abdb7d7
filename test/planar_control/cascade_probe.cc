// Test helper for the closed-loop cascade tests: records what the processes exchange
// (ground truth, teleop, plans, motor commands) as CSV files in --out DIR until
// SIGINT/SIGTERM. The checks live in check_cascade.py.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>

#include "common/node.h"
#include "occ/motor_cmd_t.hpp"
#include "occ/sim_truth_t.hpp"
#include "occ/teleop_t.hpp"
#include "occ/wheel_speeds_t.hpp"
#include "occ/wheel_state_t.hpp"

namespace {

struct File {
  explicit File(const std::string& path) : f(std::fopen(path.c_str(), "w")) {}
  ~File() {
    if (f != nullptr) std::fclose(f);
  }
  std::FILE* f;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"records sim truth, teleop, plans and motor commands as CSV"};
  std::string lcm_url, out;
  app.add_option("--lcm-url", lcm_url, "LCM URL");
  app.add_option("--out", out, "output directory")->required();
  CLI11_PARSE(app, argc, argv);
  lcm::LCM lcm(occ::ResolveLcmUrl(lcm_url));
  if (!lcm.good()) return 1;
  File truth(out + "/truth.csv"), teleop(out + "/teleop.csv"), plan(out + "/plan.csv"),
      cmd(out + "/cmd.csv"), wheel(out + "/wheel.csv");
  if (!truth.f || !teleop.f || !plan.f || !cmd.f || !wheel.f) return 1;
  std::fprintf(truth.f, "utime,seq,plane_x_m,plane_y_m,yaw_rad,yaw_rate_rad_s,speed_m_s\n");
  std::fprintf(teleop.f, "utime,seq,v,w,deadman\n");
  std::fprintf(plan.f, "utime,seq,enable,s0,s1,s2,s3\n");
  std::fprintf(cmd.f, "utime,seq,enable,v0,v1,v2,v3\n");
  std::fprintf(wheel.f, "utime,seq,s0,s1,s2,s3\n");
  constexpr int kQueue = 10000;  // record everything
  occ::Subscribe<occ::sim_truth_t>(
      lcm, occ::channel::kSimTruth, kQueue, [&](const occ::sim_truth_t& m) {
        std::fprintf(truth.f, "%ld,%ld,%.9f,%.9f,%.9f,%.9f,%.9f\n", static_cast<long>(m.utime),
                     static_cast<long>(m.seq), m.plane_x_m, m.plane_y_m, m.yaw_rad,
                     m.yaw_rate_rad_s, m.speed_m_s);
      });
  occ::Subscribe<occ::teleop_t>(lcm, occ::channel::kTeleop, kQueue, [&](const occ::teleop_t& m) {
    std::fprintf(teleop.f, "%ld,%ld,%.9f,%.9f,%d\n", static_cast<long>(m.utime),
                 static_cast<long>(m.seq), m.linear_speed_m_s, m.angular_speed_rad_s,
                 m.deadman ? 1 : 0);
  });
  occ::Subscribe<occ::wheel_speeds_t>(
      lcm, occ::channel::kWheelPlan, kQueue, [&](const occ::wheel_speeds_t& m) {
        std::fprintf(plan.f, "%ld,%ld,%d,%.9f,%.9f,%.9f,%.9f\n", static_cast<long>(m.utime),
                     static_cast<long>(m.seq), m.enable ? 1 : 0, m.speed_m_s[0], m.speed_m_s[1],
                     m.speed_m_s[2], m.speed_m_s[3]);
      });
  occ::Subscribe<occ::motor_cmd_t>(
      lcm, occ::channel::kMotorCmd, kQueue, [&](const occ::motor_cmd_t& m) {
        std::fprintf(cmd.f, "%ld,%ld,%d,%.9f,%.9f,%.9f,%.9f\n", static_cast<long>(m.utime),
                     static_cast<long>(m.seq), m.enable ? 1 : 0, m.velocity_rad_s[0],
                     m.velocity_rad_s[1], m.velocity_rad_s[2], m.velocity_rad_s[3]);
      });
  occ::Subscribe<occ::wheel_state_t>(
      lcm, occ::channel::kWheelState, kQueue, [&](const occ::wheel_state_t& m) {
        std::fprintf(wheel.f, "%ld,%ld,%.9f,%.9f,%.9f,%.9f\n", static_cast<long>(m.utime),
                     static_cast<long>(m.seq), m.speed_m_s[0], m.speed_m_s[1], m.speed_m_s[2],
                     m.speed_m_s[3]);
      });
  occ::HealthCounters counters;
  counters.ready = true;
  occ::RunOptions options;
  options.node_name = "cascade_probe";
  return occ::RunNode(lcm, counters, options);
}
