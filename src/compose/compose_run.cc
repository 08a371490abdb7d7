// occ_compose_run: one run of the in-process composition (composition.h) on a track,
// with the §8 measures per edge.
//   in:  --track FILE, --mode (the demo's mode names, or exact_ratio: the simulator alone
//        following q_m from ground truth), config/*.yaml under --repo,
//        --radius-scale / --angle-error-deg (the simulated robot and the announcements
//        differ from the controllers' config)
//   out: one JSON object on stdout: per edge edge peak, absolute peak, fight, common
//        part; slip; finished/stalled
#include <CLI/CLI.hpp>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "compose/composition.h"
#include "sim/physics/run.h"

namespace {

const std::map<std::string, occ::compose::Stages>& Modes() {
  using occ::compose::Stages;
  static const std::map<std::string, Stages> modes = {
      {"uncontrolled", Stages{}},
      {"ff_thesis", Stages{true, occ::ff::Mode::kThesisTime, false, occ::feedback::Mode::kDefault}},
      {"ff_exact", Stages{true, occ::ff::Mode::kExact, false, occ::feedback::Mode::kDefault}},
      {"fb_thesis", Stages{false, occ::ff::Mode::kExact, true, occ::feedback::Mode::kThesis}},
      {"fb", Stages{false, occ::ff::Mode::kExact, true, occ::feedback::Mode::kDefault}},
      {"ff_fb", Stages{true, occ::ff::Mode::kExact, true, occ::feedback::Mode::kDefault}},
  };
  return modes;
}

// One edge's measures (null where the run does not cover the edge). nlohmann::json
// writes a NaN measure as null (JSON has no NaN).
nlohmann::ordered_json EdgeJson(const std::optional<occ::sim::EdgeMeasures>& m) {
  if (!m) return nullptr;
  return {{"edge_peak_nm", m->edge_peak_nm},  {"abs_peak_nm", m->peak_abs_nm},
          {"peak_motor", m->peak_motor},      {"fight_nm", m->fight_nm},
          {"fight_abs_nm", m->fight_abs_nm},  {"common_nm", m->common_nm},
          {"common_abs_nm", m->common_abs_nm}};
}

void WriteCsv(const std::string& file, const occ::compose::RunResult& r) {
  std::FILE* f = std::fopen(file.c_str(), "w");
  if (f == nullptr) throw std::runtime_error(file + ": cannot write");
  std::fprintf(f,
               "t_s,s_front_m,s_rear_m,tq0,tq1,tq2,tq3,plan0,in0,in3,out0,out1,out2,out3,"
               "u_left,u_right,fb_diff_nm,ff_q_motor,spring0,spring3\n");
  for (const auto& t : r.ticks) {
    const occ::wheel_speeds_t& in = t.ff.stage.empty() ? t.plan : t.ff;
    const occ::wheel_speeds_t& out = t.fb.stage.empty() ? in : t.fb;
    std::fprintf(f, "%.4f,%.6f,%.6f,%.4f,%.4f,%.4f,%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,",
                 t.motor_state.utime * 1e-6, t.truth.s_front_m, t.truth.s_rear_m,
                 t.wheel_state.torque_nm[0], t.wheel_state.torque_nm[1], t.wheel_state.torque_nm[2],
                 t.wheel_state.torque_nm[3], t.plan.speed_m_s[0], in.speed_m_s[0], in.speed_m_s[3],
                 out.speed_m_s[0], out.speed_m_s[1], out.speed_m_s[2], out.speed_m_s[3]);
    std::fprintf(f, "%.6f,%.6f,%.4f,%.4f,%.4f,%.4f\n", t.fb_status.correction_m_s, 0.0,
                 t.fb_status.torque_diff_nm, t.ff_status.q_motor, t.truth.spring_torque_nm[0],
                 t.truth.spring_torque_nm[3]);
  }
  std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"in-process composition of the control stages with the simulator"};
  std::string repo = ".", track_file = "sim/tracks/reference.yaml", mode = "fb";
  double radius_scale = 1.0, angle_error_deg = 0.0, speed = 0.0, max_time_s = 600.0;
  uint64_t seed = 1;
  double kp = -1.0, ki = -1.0, filter_hz = -1.0, slowdown = -1.0;
  std::string csv;
  app.add_option("--repo", repo, "repository root (config/ is read from here)");
  app.add_option("--track", track_file, "track file")->check(CLI::ExistingFile);
  app.add_option("--mode", mode,
                 "uncontrolled, ff_thesis, ff_exact, fb_thesis, fb, ff_fb, "
                 "exact_ratio");
  app.add_option("--radius-scale", radius_scale, "simulated wheel radius / configured");
  app.add_option("--angle-error-deg", angle_error_deg, "added to every announced angle");
  app.add_option("--speed", speed, "mission speed [m/s] (default: the track's)");
  app.add_option("--seed", seed, "simulator seed");
  app.add_option("--max-time", max_time_s, "simulated seconds at most");
  app.add_option("--fb-kp", kp, "override feedback kp_m_s_per_nm");
  app.add_option("--fb-ki", ki, "override feedback ki_m_s_per_nm_s");
  app.add_option("--fb-filter-hz", filter_hz, "override feedback filter_hz");
  app.add_option("--fb-max-slowdown", slowdown, "override feedback max_slowdown");
  app.add_option("--csv", csv, "write every tick (time, positions, torques, set-points) here");
  CLI11_PARSE(app, argc, argv);

  const bool exact_ratio = mode == "exact_ratio";
  if (!exact_ratio && Modes().count(mode) == 0) {
    std::fprintf(stderr, "occ_compose_run: unknown --mode %s\n", mode.c_str());
    return 2;
  }
  try {
    occ::compose::ComposeConfig config = occ::compose::LoadComposeConfig(
        repo, track_file, exact_ratio ? occ::compose::Stages{} : Modes().at(mode));
    config.sim.seed = seed;
    config.sim_robot.geometry.wheel_radius_m *= radius_scale;
    config.announced_angle_error_deg = angle_error_deg;
    if (speed > 0.0) config.speed_m_s = speed;
    if (kp >= 0.0) config.feedback.kp_m_s_per_nm = kp;
    if (ki >= 0.0) config.feedback.ki_m_s_per_nm_s = ki;
    if (filter_hz > 0.0) config.feedback.filter_hz = filter_hz;
    if (slowdown >= 0.0) config.feedback.max_slowdown = slowdown;
    std::vector<std::optional<occ::sim::EdgeMeasures>> edges;
    double slip = 0.0;
    bool finished = false, stalled = false;
    if (exact_ratio) {
      occ::sim::Simulator sim(config.sim_robot, config.track, config.sim);
      const occ::sim::RunResult r =
          occ::sim::RunTrack(&sim, occ::sim::Drive::kExactRatio, config.speed_m_s, max_time_s);
      for (const auto& span :
           occ::sim::CornerEdges(sim.path(), config.sim_robot.geometry.wheel_distance_m)) {
        edges.push_back(occ::sim::MeasureEdge(r.samples, {span.begin_s_m, span.end_s_m}));
      }
      slip = occ::sim::Slip(r.motor_travel_rad, config.sim_robot.gear_ratio,
                            config.sim_robot.geometry.wheel_radius_m, r.real_distance_m);
      finished = r.finished;
      stalled = r.stalled;
    } else {
      const occ::compose::RunResult r = occ::compose::Run(config, max_time_s, !csv.empty());
      if (!csv.empty()) WriteCsv(csv, r);
      for (const auto& e : r.edges) edges.push_back(e.measures);
      slip = r.slip;
      finished = r.finished;
      stalled = r.stalled;
    }
    // The track's path escaped by nlohmann::json.
    nlohmann::ordered_json out = {{"mode", mode},
                                  {"track", track_file},
                                  {"speed_m_s", config.speed_m_s},
                                  {"slip_percent", 100.0 * slip},
                                  {"finished", finished},
                                  {"stalled", stalled},
                                  {"edges", nlohmann::ordered_json::array()}};
    for (const auto& e : edges) out["edges"].push_back(EdgeJson(e));
    std::printf("%s\n", out.dump(2).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "occ_compose_run: %s\n", e.what());
    return 1;
  }
  return 0;
}
