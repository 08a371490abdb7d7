// occ_bench_sim: physics speed as a multiple of real time, and the §8 measures of one
// open-loop run (equal set speeds = uncontrolled, or the exact motor ratio).
//
//   track file + robot file --> Simulator stepped in-process (no LCM)
//   --> real-time multiple, per-edge peak / fight / common-mode torque, slip (stdout)
//   --> optional CSV of the per-tick samples
#include <CLI/CLI.hpp>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>

#include "sim/physics/run.h"

namespace {

using Samples = std::vector<occ::sim::MeasureSample>;

// The §8 fight of every partial sum of the rebuilt torque over the edge window of the
// reported torque, then the reported fight.
void PrintDecomposition(const std::array<Samples, occ::sim::kNumTorqueTerms>& terms,
                        const occ::sim::EdgeFeature& feature, const occ::sim::EdgeMeasures& edge) {
  std::printf("  rebuilt from ground truth, fight (common-mode) of each partial sum:");
  for (int term = 0; term < occ::sim::kNumTorqueTerms; ++term) {
    // Window and baseline follow from the wheel-centre travel, the same in every series:
    // every partial sum is measured over the reported torque's window.
    const auto m = occ::sim::MeasureEdge(terms[term], feature);
    std::printf("%s %s %.3f (%.3f)", term == 0 ? "" : " ->", occ::sim::TorqueTermName(term),
                m->fight_nm, m->common_nm);
  }
  std::printf(" N m; reported %.3f (%.3f) N m\n", edge.fight_nm, edge.common_nm);
}

// Front minus rear of a per-motor quantity, pair means: (FL + FR)/2 - (RR + RL)/2.
double FrontMinusRear(const std::array<double, 4>& x) {
  return 0.5 * (x[0] + x[1]) - 0.5 * (x[2] + x[3]);
}

// Each motor's deviation from the geometry since the run's start, motor side:
//   x_i = motor travel - N (wheel-centre travel / r + pitch change),
// split into the spring wind-up N (delta_i - delta_i(0)), delta = motor angle / N - wheel
// angle (both relative to the body), and the rest, creep and slip at the contact.
// Printed front minus rear at the tick of the reported fight's maximum in the window and
// at the window's start (what the edge inherits), with the spring fight (k/N) N delta / 2
// it makes (docs/DESIGN.md §8's fight of the spring torques, before the baseline median).
void PrintWindUp(const occ::RobotConfig& robot, const occ::sim::RunResult& run,
                 const occ::sim::EdgeMeasures& edge) {
  const double n = robot.gear_ratio, r = robot.geometry.wheel_radius_m;
  const occ::sim::Truth& t0 = run.truths.front();
  auto split = [&](size_t k) {
    const occ::sim::Truth& t = run.truths[k];
    std::array<double, 4> x{}, windup{};
    for (int i = 0; i < 4; ++i) {
      const double travel = occ::IsFront(i) ? t.s_front_m - t0.s_front_m : t.s_rear_m - t0.s_rear_m;
      x[i] = t.motor_angle_rad[i] - t0.motor_angle_rad[i] -
             n * (travel / r + t.pitch_rad - t0.pitch_rad);
      const double delta = t.motor_angle_rad[i] / n - t.wheel_angle_rad[i];
      const double delta0 = t0.motor_angle_rad[i] / n - t0.wheel_angle_rad[i];
      windup[i] = n * (delta - delta0);
    }
    return std::pair{FrontMinusRear(x), FrontMinusRear(windup)};
  };
  size_t peak = edge.window_begin;
  double worst = -1.0;
  for (size_t k = edge.window_begin; k < edge.window_end; ++k) {
    const double f = std::abs(0.5 * FrontMinusRear(run.samples[k].wheel_torque_nm));
    if (f > worst) {
      worst = f;
      peak = k;
    }
  }
  const double k_over_n = robot.drivetrain_stiffness_nm_rad / n;
  for (const auto& [what, k] :
       {std::pair{"reported fight's peak", peak}, std::pair{"window start", edge.window_begin}}) {
    const auto [x, windup] = split(k);
    std::printf(
        "  deviation from the geometry, front - rear, at the %s (%.2f s): %.3f rad (motor side), "
        "spring wind-up %.3f rad, creep and slip %.4f rad; (k/N) wind-up / 2 = %.3f N m\n",
        what, run.truths[k].time_s, x, windup, x - windup, 0.5 * k_over_n * windup);
  }
}

// Reported minus the full rebuild, tick by tick over the run after the start-up (the
// drives bring the rotors from rest within a few ms, faster than a tick resolves).
void PrintRebuildError(const Samples& rebuilt, const Samples& reported) {
  constexpr double kStartUp_s = 0.1;
  double sum2 = 0.0, worst = 0.0;
  size_t n = 0;
  for (size_t k = 0; k < reported.size(); ++k) {
    if (reported[k].time_s < kStartUp_s) continue;
    for (int i = 0; i < 4; ++i) {
      const double d = reported[k].wheel_torque_nm[i] - rebuilt[k].wheel_torque_nm[i];
      sum2 += d * d;
      worst = std::max(worst, std::abs(d));
      ++n;
    }
  }
  std::printf(
      "reported - rebuilt wheel torque after %.1f s, %zu readings: rms %.4f N m, max %.4f N m\n",
      kStartUp_s, n, std::sqrt(sum2 / double(std::max<size_t>(n, 1))), worst);
}

using Terms = std::array<Samples, occ::sim::kNumTorqueTerms>;

struct Flags {
  std::string track_file = "sim/tracks/reference.yaml", robot_file = "config/robot.yaml";
  std::string drive = "equal", csv;
  double rate_hz = 1000.0, substep_s = 0.0005, speed = 0.0;
  int order = 2;
  uint64_t seed = 1;
  bool decompose = false, no_noise = false;
};

void AddFlags(CLI::App& app, Flags* f) {
  app.add_option("--track", f->track_file, "track file")->check(CLI::ExistingFile);
  app.add_option("--robot", f->robot_file, "robot file")->check(CLI::ExistingFile);
  app.add_option("--rate-hz", f->rate_hz, "tick rate")->check(CLI::Range(10.0, 100000.0));
  app.add_option("--substep-s", f->substep_s, "max integration substep")
      ->check(CLI::Range(1e-6, 0.01));
  app.add_option("--order", f->order, "Runge-Kutta order (2 or 4)")->check(CLI::IsMember({2, 4}));
  app.add_option("--seed", f->seed, "seed of spread and noise");
  app.add_option("--speed", f->speed, "rim speed [m/s] (default: the track's)");
  app.add_option("--drive", f->drive,
                 "equal (uncontrolled), exact (q_m speeds from ground truth) or exact-position "
                 "(q_m followed in position, equal wind-up)")
      ->check(CLI::IsMember({"equal", "exact", "exact-position"}));
  app.add_option("--csv", f->csv, "write per-tick samples here");
  app.add_flag("--decompose", f->decompose,
               "per edge, the fight of the reported torque rebuilt from ground truth term by "
               "term: spring torque, gear efficiency by power direction, nominal k_t and eta, "
               "motor friction, rotor acceleration (sim/README.md, Validation 4)");
  app.add_flag("--no-current-noise", f->no_noise, "report the currents without sensor noise");
}

// Physics alone: Step() with equal targets for 60 simulated seconds, nothing recorded.
void BenchPhysics(const occ::RobotConfig& robot, const occ::sim::Track& track,
                  const occ::sim::SimOptions& o, double rate_hz) {
  occ::sim::Simulator bench(robot, track, o);
  const auto targets = occ::sim::EqualTargets(robot, track.drive_speed_m_s);
  const int ticks = static_cast<int>(60.0 * rate_hz);
  const auto w0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  for (int k = 0; k < ticks; ++k) bench.Step(targets);
  const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  std::printf(
      "physics alone: %.0f s simulated in %.3f s CPU (%.3f s wall): %.0fx real time at %.0f Hz "
      "(%.0fx by wall clock on this shared machine)\n",
      bench.time_s(), cpu, wall, bench.time_s() / cpu, rate_hz, bench.time_s() / wall);
}

occ::sim::Drive ParseDrive(const std::string& drive) {
  return drive == "equal"   ? occ::sim::Drive::kEqual
         : drive == "exact" ? occ::sim::Drive::kExactRatio
                            : occ::sim::Drive::kExactPosition;
}

// The §8 measures of every corner edge, on the reported torque and on the ground-truth
// spring torques (docs/DESIGN.md §8: beside the reported torque): what the drivetrain really
// carries, without the current-based reading's efficiency, friction and rotor terms.
void PrintEdges(const occ::RobotConfig& robot, const occ::sim::Simulator& sim,
                const occ::sim::RunResult& run, const Terms* terms) {
  const auto edges = occ::sim::CornerEdges(sim.path(), robot.geometry.wheel_distance_m);
  Samples springs = run.samples;
  for (size_t k = 0; k < springs.size(); ++k) {
    springs[k].wheel_torque_nm = run.truths[k].spring_torque_nm;
  }
  for (size_t e = 0; e < edges.size(); ++e) {
    const occ::sim::EdgeFeature feature{edges[e].begin_s_m, edges[e].end_s_m};
    const auto m = occ::sim::MeasureEdge(run.samples, feature);
    if (!m) {
      std::printf("edge %zu: window not covered\n", e);
      continue;
    }
    std::printf(
        "edge %zu [%.1f, %.1f] mm: peak |tau| %.3f N m, edge peak %.3f N m (motor %d), fight "
        "%.3f N m (abs %.3f), common-mode %.3f N m (abs %.3f), window %.1f-%.1f s\n",
        e, edges[e].begin_s_m * 1e3, edges[e].end_s_m * 1e3, m->peak_abs_nm, m->edge_peak_nm,
        m->peak_motor, m->fight_nm, m->fight_abs_nm, m->common_nm, m->common_abs_nm,
        m->window_begin_time_s, m->window_end_time_s);
    const auto s = occ::sim::MeasureEdge(springs, feature);
    std::printf("  spring torques: edge peak %.3f N m, fight %.3f N m, common-mode %.3f N m\n",
                s->edge_peak_nm, s->fight_nm, s->common_nm);
    if (terms != nullptr) {
      PrintDecomposition(*terms, feature, *m);
      PrintWindUp(robot, run, *m);
    }
  }
}

// Whole-run figures: slip by the thesis' method, the largest spring torque and wheel slip,
// and the energy balance.
void PrintTotals(const occ::RobotConfig& robot, const occ::sim::Simulator& sim,
                 const occ::sim::RunResult& run) {
  double max_spring = 0, max_slip = 0;
  for (const auto& t : run.truths) {
    for (int i = 0; i < 4; ++i) {
      max_spring = std::max(max_spring, std::abs(t.spring_torque_nm[i]));
      max_slip = std::max(max_slip, std::abs(t.wheel_slip[i]));
    }
  }
  const occ::drivetrain::DrivetrainModel model = occ::drivetrain::ModelFromRobot(robot);
  const double slip =
      occ::sim::Slip(occ::drivetrain::MotorTravelToWheel(run.motor_travel_rad, model),
                     robot.geometry.wheel_radius_m, run.real_distance_m);
  const occ::sim::EnergyBalance e = sim.energy();
  std::printf(
      "slip (Table D.1 method) %.4f %%, max |spring torque| %.3f N m, max |wheel slip| %.4f\n",
      slip * 100, max_spring, max_slip);
  std::printf(
      "energy: in %.4f J, losses %.4f J, stored %.4f J (gravity %.4f J), residual %.3g %%\n",
      e.in_j, e.loss_j(), e.stored_j, e.gravity_j, 100 * e.residual_j() / e.in_j);
}

// One row a tick; with --decompose, the full rebuild from ground truth beside the reported
// torque.
void WriteCsv(const std::string& path, const occ::sim::RunResult& run, const Terms* terms) {
  std::ofstream f(path);
  f << "time_s,s_front_m,s_rear_m,tau_fl,tau_fr,tau_rr,tau_rl,spring_fl,spring_fr,spring_rr,"
       "spring_rl,normal_fl,normal_rr";
  if (terms != nullptr) f << ",rebuilt_fl,rebuilt_fr,rebuilt_rr,rebuilt_rl";
  f << '\n';
  for (size_t k = 0; k < run.samples.size(); ++k) {
    const auto& s = run.samples[k];
    const auto& t = run.truths[k];
    f << s.time_s << ',' << s.s_lead_m << ',' << s.s_trail_m;
    for (double x : s.wheel_torque_nm) f << ',' << x;
    for (double x : t.spring_torque_nm) f << ',' << x;
    f << ',' << t.normal_force_n[0] << ',' << t.normal_force_n[2];
    if (terms != nullptr) {
      for (double x : terms->back()[k].wheel_torque_nm) f << ',' << x;
    }
    f << '\n';
  }
}

void Run(const Flags& flags) {
  const occ::RobotConfig robot = occ::LoadRobotConfig(flags.robot_file);
  const occ::sim::Track track = occ::sim::LoadTrack(flags.track_file);
  occ::sim::SimOptions o;
  o.tick_s = 1.0 / flags.rate_hz;
  o.max_substep_s = flags.substep_s;
  o.integrator_order = flags.order;
  o.seed = flags.seed;
  o.sensor_noise = !flags.no_noise;
  BenchPhysics(robot, track, o, flags.rate_hz);
  occ::sim::Simulator sim(robot, track, o);
  const double v = flags.speed > 0 ? flags.speed : track.drive_speed_m_s;
  const occ::sim::Drive d = ParseDrive(flags.drive);
  const occ::sim::RunResult run = occ::sim::RunTrack(&sim, d, v, 600.0, true);
  if (d == occ::sim::Drive::kExactPosition) {
    // ExactPositionDrive's correction gain: a quarter of the drive's slowest hold pole.
    const occ::sim::ExactPositionDrive position(sim);
    std::printf("exact-position: drive hold pole %.2f /s, correction gain K %.2f /s\n",
                occ::sim::DriveHoldPole(robot), position.correction_gain_1_s());
  }
  std::printf("track %s, drive %s at %.1f mm/s, %.0f Hz tick, substep %.3g s, RK%d\n",
              flags.track_file.c_str(), flags.drive.c_str(), v * 1e3, flags.rate_hz,
              flags.substep_s, flags.order);
  std::printf("simulated %.2f s in %.3f s wall: %.0fx real time (%s)\n", run.sim_s, run.wall_s,
              run.sim_s / run.wall_s,
              run.finished ? "finished" : (run.stalled ? "STALLED" : "time limit"));
  const Terms terms = flags.decompose ? occ::sim::DecomposeReportedTorque(sim, run) : Terms{};
  const Terms* rebuilt = flags.decompose ? &terms : nullptr;
  PrintEdges(robot, sim, run, rebuilt);
  if (rebuilt != nullptr) PrintRebuildError(terms.back(), run.samples);
  PrintTotals(robot, sim, run);
  if (!flags.csv.empty()) WriteCsv(flags.csv, run, rebuilt);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulator benchmark and open-loop run (docs/DESIGN.md §7, §8)"};
  Flags flags;
  AddFlags(app, &flags);
  CLI11_PARSE(app, argc, argv);
  try {
    Run(flags);
  } catch (const std::exception& e) {
    std::cerr << "occ_bench_sim: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
