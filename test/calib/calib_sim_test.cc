// End to end: a robot file with motor constants unlike the defaults (random, seeded), the
// calibration mission recorded in the simulator through the launcher's sim graph, then
// occ_calibrate. Resistance, back-EMF, torque constant and the (effective) viscous and
// Coulomb friction must be within 2 % of the simulated motor's, and their standard
// deviations must cover their errors (3 sigma). The inertia is not fitted by default:
// printed, not asserted (calib/README.md, "Known gaps"). The truth comes from the
// simulator's own drawn motors and the model's equations (effective friction and inertia
// at the motor).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "common/robot_config.h"
#include "drivetrain/drivetrain_model.h"
#include "record_and_calibrate.h"
#include "sim/physics/simulator.h"
#include "sim/physics/track.h"

namespace occ::calib {
namespace {

namespace fs = std::filesystem;

struct Truth {
  double r, ke, kt, b, tc, j;
};

// The simulated motor as the calibration defines its constants (calib/README.md). At a
// steady speed w on flat ground the simulator's motor carries
//   k_t i = b w + tau_c s(w) + (r mu_r N_mean + k (delta_i - delta_mean)) / (N eta)
// with the spring wind-ups delta (the fit's fight term, from the encoders): no reflected
// term is proportional to w, so the viscous friction is the motor's own. The effective
// Coulomb friction is the constant the sign functions multiply far from zero speed; the
// simulator regularises its two parts differently near zero (the motor's as
// w / (|w| + w_s), the rolling resistance's as v / sqrt(v^2 + v_s^2) in ground speed) and
// its gear's power blend takes about (1/eta - eta)/2 * P_s / w off the load: the fit
// models both as known loads from the robot file (calib/README.md, "Mechanical"), so
// they are not part of the truth.
Truth TruthOf(const sim::MotorInstance& m, const RobotConfig& robot) {
  const double gear = robot.gear_ratio, r = robot.geometry.wheel_radius_m;
  const double normal = robot.magnet_force_n + robot.mass_kg * 9.81 / kNumWheels;
  const double rolling = robot.rolling_resistance * normal * r / (gear * m.gear_efficiency);
  const double robot_inertia =
      robot.mass_kg / kNumWheels * r * r / (gear * gear * m.gear_efficiency);
  return {m.resistance_ohm,   m.back_emf_v_s_rad,     m.torque_constant_nm_a,
          m.viscous_nm_s_rad, m.coulomb_nm + rolling, m.rotor_inertia_kg_m2 + robot_inertia};
}

TEST(CalibrationInTheSimulator, FitsResistanceBackEmfTorqueConstantAndFrictionWithinTwoPercent) {
  const fs::path dir = e2e::FreshDir("occ_calib_sim_");

  // Motor constants unlike the defaults: seeded random factors per constant.
  YAML::Node yaml = YAML::LoadFile("config/robot.yaml");
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto scale = [&](const char* key, double lo, double hi) {
    const double f = lo + (hi - lo) * u(rng);
    yaml["motor"][key] = yaml["motor"][key].as<double>() * f;
  };
  scale("resistance_ohm", 0.8, 1.25);
  const double k = 0.85 + 0.3 * u(rng);  // one magnet: k_t and k_e move together
  yaml["motor"]["torque_constant_nm_a"] = yaml["motor"]["torque_constant_nm_a"].as<double>() * k;
  yaml["motor"]["back_emf_v_s_rad"] = yaml["motor"]["back_emf_v_s_rad"].as<double>() * k;
  scale("viscous_friction_nm_s_rad", 0.5, 2.0);
  scale("coulomb_friction_nm", 0.5, 2.0);
  scale("rotor_inertia_kg_m2", 0.8, 1.25);
  const fs::path robot_file = dir / "robot.yaml";
  {
    std::ofstream f(robot_file);
    f << yaml;
  }
  const RobotConfig robot = LoadRobotConfig(robot_file.string());

  fs::path out;
  ASSERT_NO_FATAL_FAILURE(e2e::RecordAndCalibrate(
      dir,
      " --set SIM_ROBOT=" + robot_file.string() +
          " --set TRACK=sim/tracks/flat.yaml --set MISSION=config/missions/calibration.yaml"
          " --set DURATION_S=80",
      &out));

  // The drivetrain manager loads the file: its torque gains are the fitted k_t's.
  const RobotConfig nominal = LoadRobotConfig("config/robot.yaml");
  const drivetrain::DrivetrainModel model =
      drivetrain::LoadCalibration(out.string(), drivetrain::ModelFromRobot(nominal));

  // The same simulated robot: the graph's seed (1) draws the same per-motor spread.
  sim::SimOptions options;
  options.seed = 1;
  const sim::Simulator simulator(robot, sim::LoadTrack("sim/tracks/flat.yaml"), options);
  const YAML::Node fit = YAML::LoadFile(out.string())["fit"];
  const char* names[] = {"FL", "FR", "RR", "RL"};
  for (int i = 0; i < kNumWheels; ++i) {
    const Truth t = TruthOf(simulator.motors()[i], robot);
    struct Expected {
      const char* key;
      double truth;
      bool asserted;  // within 2 %
      bool covered;   // error within 3 sigma
    };
    const Expected expected[] = {{"resistance_ohm", t.r, true, true},
                                 {"back_emf_v_s_rad", t.ke, true, true},
                                 {"torque_constant_nm_a", t.kt, true, true},
                                 {"coulomb_friction_nm", t.tc, true, true},
                                 {"viscous_friction_nm_s_rad", t.b, true, true},
                                 {"inertia_kg_m2", t.j, false, false}};
    EXPECT_NEAR(model.motors[i].torque_gain_nm_a,
                fit[names[i]]["torque_constant_nm_a"]["value"].as<double>() * nominal.gear_ratio *
                    nominal.gear_efficiency,
                1e-9);
    for (const Expected& x : expected) {
      const YAML::Node e = fit[names[i]][x.key];
      if (!x.asserted && !e["fitted"].as<bool>()) continue;
      ASSERT_TRUE(e["fitted"].as<bool>()) << names[i] << " " << x.key << ": " << e["note"];
      const double value = e["value"].as<double>(), sigma = e["sigma"].as<double>();
      const double error = value - x.truth;
      std::printf("%s %-26s truth %.5g fitted %.5g error %+.3f %% sigma %.3f %% (%.1f sigma)%s\n",
                  names[i], x.key, x.truth, value, 100 * error / x.truth, 100 * sigma / x.truth,
                  error / sigma,
                  !x.asserted  ? "  [not asserted]"
                  : !x.covered ? "  [sigma coverage not asserted]"
                               : "");
      if (x.asserted) {
        EXPECT_LE(std::abs(error), 0.02 * x.truth) << names[i] << " " << x.key;
      }
      if (x.covered) {
        EXPECT_LE(std::abs(error), 3.0 * sigma) << names[i] << " " << x.key;
      }
    }
  }
  if (!HasFailure()) fs::remove_all(dir);  // kept on failure: the run and its logs
}

}  // namespace
}  // namespace occ::calib
