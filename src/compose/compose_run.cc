// occ_compose_run: one run of the in-process composition (composition.h) on a track,
// with the §8 measures per edge.
//   in:  --track FILE, --mode (a name of compose/modes.h, or exact_ratio / exact_position:
//        the simulator alone following q_m from ground truth in speed / in position, the
//        latter the fight-free reference of compose/removable.h), config/*.yaml under --repo,
//        --radius-scale / --angle-error-deg (the simulated robot and the announcements
//        differ from the controllers' config)
//   out: one JSON object on stdout: per edge edge peak, absolute peak, fight, common
//        part; slip; finished/stalled; the judging limits (margin, current limit);
//        --list-modes: the mode table with config/graphs/sim.yaml's variables, one per line
#include <CLI/CLI.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "compose/composition.h"
#include "compose/modes.h"
#include "compose/removable.h"
#include "sim/physics/run.h"

namespace {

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

// The simulator alone from ground truth, or the composition, as one run's measures.
occ::compose::ReferenceRun RunOnce(const occ::compose::ComposeConfig& config,
                                   const std::string& mode, double max_time_s,
                                   const std::string& csv) {
  if (mode == "exact_ratio" || mode == "exact_position") {
    const auto drive =
        mode == "exact_ratio" ? occ::sim::Drive::kExactRatio : occ::sim::Drive::kExactPosition;
    return occ::compose::RunReference(config, drive, max_time_s);
  }
  const occ::compose::RunResult r = occ::compose::Run(config, max_time_s, !csv.empty());
  if (!csv.empty()) WriteCsv(csv, r);
  occ::compose::ReferenceRun out;
  for (const auto& e : r.edges) out.edges.push_back(e.measures);
  out.slip = r.slip;
  out.finished = r.finished;
  out.stalled = r.stalled;
  return out;
}

void PrintRun(const std::string& mode, const std::string& track_file,
              const occ::compose::ComposeConfig& config, const occ::compose::ReferenceRun& r) {
  const occ::compose::JudgeLimits limits = occ::compose::LimitsOf(config);
  nlohmann::ordered_json out = {{"mode", mode},  // the track's path escaped by the library
                                {"track", track_file},
                                {"speed_m_s", config.speed_m_s},
                                {"slip_percent", 100.0 * r.slip},
                                {"finished", r.finished},
                                {"stalled", r.stalled},
                                {"margin_nm", limits.margin_nm},
                                {"noise_nm", limits.noise_nm},
                                {"current_limit_nm", limits.current_limit_nm},
                                {"edges", nlohmann::ordered_json::array()}};
  for (const auto& e : r.edges) out["edges"].push_back(EdgeJson(e));
  std::printf("%s\n", out.dump(2).c_str());
}

struct Options {
  std::string repo = ".", track_file = "sim/tracks/reference.yaml", mode = "fb", csv;
  double radius_scale = 1.0, angle_error_deg = 0.0, speed = 0.0, max_time_s = 600.0;
  uint64_t seed = 1;
  double kp = -1.0, ki = -1.0, filter_hz = -1.0, slowdown = -1.0;
  bool list_modes = false;
};

void AddOptions(CLI::App* app, Options* o) {
  app->add_option("--repo", o->repo, "repository root (config/ is read from here)");
  app->add_option("--track", o->track_file, "track file")->check(CLI::ExistingFile);
  std::string modes;
  for (const occ::compose::ControlMode& m : occ::compose::ControlModes()) {
    modes += std::string(m.name) + ", ";
  }
  app->add_option("--mode", o->mode, modes + "exact_ratio, exact_position");
  app->add_flag("--list-modes", o->list_modes,
                "print the mode table (name FF_ENABLED FF_MODE FB_ENABLED FB_MODE FB_INPUT "
                "DT_INPUT) and exit");
  app->add_option("--radius-scale", o->radius_scale, "simulated wheel radius / configured");
  app->add_option("--angle-error-deg", o->angle_error_deg, "added to every announced angle");
  app->add_option("--speed", o->speed, "mission speed [m/s] (default: the track's)");
  app->add_option("--seed", o->seed, "simulator seed");
  app->add_option("--max-time", o->max_time_s, "simulated seconds at most");
  app->add_option("--fb-kp", o->kp, "override feedback kp_m_s_per_nm");
  app->add_option("--fb-ki", o->ki, "override feedback ki_m_s_per_nm_s");
  app->add_option("--fb-filter-hz", o->filter_hz, "override feedback filter_hz");
  app->add_option("--fb-max-slowdown", o->slowdown, "override feedback max_slowdown");
  app->add_option("--csv", o->csv, "write every tick (time, positions, torques, set-points) here");
}

occ::compose::ComposeConfig ConfigOf(const Options& o, const occ::compose::Stages& stages) {
  occ::compose::ComposeConfig config =
      occ::compose::LoadComposeConfig(o.repo, o.track_file, stages);
  config.sim.seed = o.seed;
  config.sim_robot.geometry.wheel_radius_m *= o.radius_scale;
  config.announced_angle_error_deg = o.angle_error_deg;
  if (o.speed > 0.0) config.speed_m_s = o.speed;
  if (o.kp >= 0.0) config.feedback.kp_m_s_per_nm = o.kp;
  if (o.ki >= 0.0) config.feedback.ki_m_s_per_nm_s = o.ki;
  if (o.filter_hz > 0.0) config.feedback.filter_hz = o.filter_hz;
  if (o.slowdown >= 0.0) config.feedback.max_slowdown = o.slowdown;
  return config;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"in-process composition of the control stages with the simulator"};
  Options o;
  AddOptions(&app, &o);
  CLI11_PARSE(app, argc, argv);
  if (o.list_modes) {
    std::fputs(occ::compose::GraphVariablesTable().c_str(), stdout);
    return 0;
  }
  const bool reference = o.mode == "exact_ratio" || o.mode == "exact_position";
  const std::optional<occ::compose::Stages> stages =
      reference ? occ::compose::Stages{} : occ::compose::FindMode(o.mode);
  if (!stages) {
    std::fprintf(stderr, "occ_compose_run: unknown --mode %s\n", o.mode.c_str());
    return 2;
  }
  try {
    const occ::compose::ComposeConfig config = ConfigOf(o, *stages);
    PrintRun(o.mode, o.track_file, config, RunOnce(config, o.mode, o.max_time_s, o.csv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "occ_compose_run: %s\n", e.what());
    return 1;
  }
  return 0;
}
