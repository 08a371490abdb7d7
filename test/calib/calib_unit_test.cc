// Calibration units: each residual functor's Jacobian against central numeric
// differences, the excitation rules, and damaged logs named by file and byte offset.
#include <ceres/ceres.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "calib/feedback_fit.h"
#include "calib/motor_fit.h"
#include "calib/run_data.h"
#include "calib/solver_util.h"
#include "common/lcm_log.h"
#include "feedforward/feedforward_controller.h"
#include "kinematics/configuration.h"
#include "kinematics/profile.h"
#include "occ/motor_state_t.hpp"
#include "occ/wheel_state_t.hpp"

namespace occ::calib {
namespace {

namespace fs = std::filesystem;

// Autodiff Jacobian of `cost` at `params` against central differences of its residual.
void ExpectJacobianMatchesNumeric(const ceres::CostFunction& cost,
                                  std::vector<std::vector<double>> params) {
  std::vector<const double*> ptrs;
  for (auto& p : params) ptrs.push_back(p.data());
  const size_t n = params.size();
  std::vector<std::vector<double>> jac(n, std::vector<double>(1));
  std::vector<double*> jac_ptrs;
  for (auto& j : jac) jac_ptrs.push_back(j.data());
  double residual = 0.0;
  ASSERT_TRUE(cost.Evaluate(ptrs.data(), &residual, jac_ptrs.data()));
  for (size_t b = 0; b < n; ++b) {
    const double x = params[b][0], h = 1e-6 * std::max(1.0, std::abs(x));
    params[b][0] = x + h;
    double up = 0.0, down = 0.0;
    ASSERT_TRUE(cost.Evaluate(ptrs.data(), &up, nullptr));
    params[b][0] = x - h;
    ASSERT_TRUE(cost.Evaluate(ptrs.data(), &down, nullptr));
    params[b][0] = x;
    const double numeric = (up - down) / (2.0 * h);
    EXPECT_NEAR(jac[b][0], numeric, 1e-6 * std::max(1.0, std::abs(numeric))) << "block " << b;
  }
}

TEST(CalibrationResiduals, ElectricalJacobianMatchesNumericDifferentiation) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    ceres::AutoDiffCostFunction<ElectricalResidual, 1, 1, 1> cost(
        new ElectricalResidual{6.0 * u(rng), 0.5 * u(rng), 800.0 * u(rng), 200.0});
    ExpectJacobianMatchesNumeric(cost, {{4.1 + u(rng)}, {13.4 + 2.0 * u(rng)}});
  }
}

TEST(CalibrationResiduals, MechanicalJacobianMatchesNumericDifferentiation) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    ceres::AutoDiffCostFunction<MechanicalResidual, 1, 1, 1, 1, 1> cost(new MechanicalResidual{
        0.1 * u(rng), 800.0 * u(rng), u(rng), 900.0 * u(rng), 1e-4 * u(rng), 1e-5 * u(rng), 700.0});
    ExpectJacobianMatchesNumeric(
        cost, {{13.4 + u(rng)}, {1.0 + 0.5 * u(rng)}, {1.1 + 0.5 * u(rng)}, {4.0 + u(rng)}});
  }
}

TEST(CalibrationResiduals, FightJacobianMatchesNumericDifferentiation) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    ceres::AutoDiffCostFunction<FightResidual, 1, 1, 1> cost(
        new FightResidual{4e-3 * u(rng), 4.0 * u(rng), 20.0});
    ExpectJacobianMatchesNumeric(cost, {{1.0 + 0.5 * u(rng)}, {0.2 * u(rng)}});
  }
}

TEST(CalibrationResiduals, VanishAtTheModelsTruth) {
  const double r = 4.1, ke = 0.0134, w = 500.0, i = 0.12;
  const ElectricalResidual e{r * i + ke * w, i, w, 1.0};
  const double r_p = r, ke_p = ke * 1e3;
  double res = 1.0;
  e(&r_p, &ke_p, &res);
  EXPECT_NEAR(res, 0.0, 1e-12);
  const double b = 1e-6, tc = 1.1e-3, j = 4e-7, a = 800.0, fight = 2e-5, smoothing = 3e-6;
  const MechanicalResidual m{
      (j * a + b * w + tc * 0.99 + fight + smoothing) / ke, w, 0.99, a, fight, smoothing, 1.0};
  const double b_p = b * 1e6, tc_p = tc * 1e3, j_p = j * 1e7;
  m(&ke_p, &b_p, &tc_p, &j_p, &res);
  EXPECT_NEAR(res, 0.0, 1e-12);
}

// The body's own motion on a flat plate (all four wheels forward together, and yaw, each
// wheel by its lateral lever) winds up no spring; a wind-up pattern outside both
// directions is returned as it is.
TEST(CalibrationFight, WindupIgnoresTheBodysTravelAndYaw) {
  const RobotConfig robot;
  const double wf = robot.geometry.w_front_m, wr = robot.geometry.w_rear_m;
  // Order FL, FR, RR, RL; left wheels at -w, right at +w.
  const std::array<double, kNumWheels> lever = {-wf, wf, wr, -wr};
  // Orthogonal to the common direction and to the yaw levers.
  const std::array<double, kNumWheels> windup = {2e-4, 2e-4, -2e-4, -2e-4};
  std::array<double, kNumWheels> travel;
  for (int j = 0; j < kNumWheels; ++j)
    travel[j] = 1.7 + 0.04 * lever[j] / robot.geometry.wheel_radius_m;
  for (int j = 0; j < kNumWheels; ++j)
    EXPECT_NEAR(WindupBeyondBodyMotion(robot, travel, j), 0.0, 1e-12);
  for (int j = 0; j < kNumWheels; ++j) travel[j] += windup[j];
  for (int j = 0; j < kNumWheels; ++j) {
    EXPECT_NEAR(WindupBeyondBodyMotion(robot, travel, j), windup[j], 1e-12) << j;
  }
}

// A synthetic log of DC motors that follow the electrical model exactly.
fs::path WriteLog(const std::string& name, bool constant_speed) {
  const fs::path path = fs::temp_directory_path() / (name + std::to_string(getpid()) + ".lcmlog");
  LogWriter log(path.string());
  for (int k = 0; k < 3000; ++k) {
    occ::motor_state_t m{};
    m.utime = 1000000 + 2000 * int64_t{k};
    m.seq = k;
    // Speed and its exact integral: the central difference of positions is the speed.
    const double t = 0.002 * k, omega = 2.0 * M_PI / 3.0;
    const double w = constant_speed ? 400.0 : 700.0 * std::sin(omega * t);
    const double p = constant_speed ? 400.0 * t : -700.0 / omega * std::cos(omega * t);
    for (int i = 0; i < 4; ++i) {
      m.position_rad[i] = p;
      m.velocity_rad_s[i] = w;
      // Current varying over ~0.3 s: the electrical fit uses 10-tick means.
      m.current_a[i] = 0.08 + 0.05 * std::sin(0.02 * k + i);
      m.voltage_v[i] = 4.1 * m.current_a[i] + 0.0134 * w;
      m.status[i] = 1;
    }
    log.Write("OCC_MOTOR_STATE", m.utime, m);
  }
  return path;
}

TEST(CalibrationExcitation, ConstantSpeedLeavesBackEmfAndFrictionUnfittedWithTheReason) {
  const fs::path log = WriteLog("occ_calib_const", true);
  MotorFitOptions o;
  o.progress = false;
  const MotorFitResult fit = FitMotors({ReadRun(log.string(), {})}, RobotConfig{}, o);
  const MotorFit& m = fit.motors[0];
  EXPECT_FALSE(m.back_emf.fitted);
  EXPECT_NE(m.back_emf.note.find("speed spans 0 rad/s"), std::string::npos) << m.back_emf.note;
  EXPECT_FALSE(m.viscous.fitted);
  EXPECT_FALSE(m.coulomb.fitted);
  EXPECT_FALSE(m.inductance.fitted);
  EXPECT_DOUBLE_EQ(m.back_emf.value, RobotConfig{}.motor.back_emf_v_s_rad);  // kept nominal
  fs::remove(log);
}

TEST(CalibrationExcitation, VaryingSpeedFitsTheElectricalModelExactly) {
  const fs::path log = WriteLog("occ_calib_vary", false);
  MotorFitOptions o;
  o.progress = false;
  const MotorFitResult fit = FitMotors({ReadRun(log.string(), {})}, RobotConfig{}, o);
  for (const MotorFit& m : fit.motors) {
    ASSERT_TRUE(m.resistance.fitted) << m.resistance.note;
    ASSERT_TRUE(m.back_emf.fitted) << m.back_emf.note;
    EXPECT_NEAR(m.resistance.value, 4.1, 4.1 * 1e-3);
    EXPECT_NEAR(m.back_emf.value, 0.0134, 0.0134 * 1e-3);
  }
  fs::remove(log);
}

// The varying-speed log's drive output reaches 9.9 V. Against the 12 V supply no window is
// near it; against a 1.7 V supply every window above the minimum speed (|V| >= 1.48 V there)
// is within the margin: the friction is not fitted, and the note says why.
TEST(CalibrationExcitation, WindowsAtTheSupplyLimitAreLeftOutAndCounted) {
  const fs::path log = WriteLog("occ_calib_supply", false);
  MotorFitOptions o;
  o.progress = false;
  const RunData run = ReadRun(log.string(), {});
  const MotorFit free = FitMotors({run}, RobotConfig{}, o).motors[0];
  EXPECT_EQ(free.supply_windows, 0u);
  EXPECT_GT(free.mechanical_windows, 0u);
  RobotConfig low;
  low.controller.supply_voltage_v = 1.7;
  const MotorFit limited = FitMotors({run}, low, o).motors[0];
  EXPECT_EQ(limited.supply_windows, free.mechanical_windows);
  EXPECT_EQ(limited.mechanical_windows, 0u);
  EXPECT_TRUE(limited.back_emf.fitted) << limited.back_emf.note;  // electrical samples kept
  EXPECT_FALSE(limited.viscous.fitted);
  EXPECT_NE(limited.viscous.note.find("windows at the supply limit left out"), std::string::npos)
      << limited.viscous.note;
  fs::remove(log);
}

// A crossing of a concave 135° edge at 10 mm/s whose wheels follow the profile exactly
// plus a wind-up of their springs (stiffness g * r at the wheel): encoder angle = profile
// angle + wind-up, torque = spring torque + the rotor's acceleration torque. The wind-up
// is already non-zero when the edge is announced. `amplitude` scales it (0: no fight).
// The fit's model is linear in the leader's wind-up (its position on the profile is read
// from its encoder): exact to the first order, hence the 0.1 % bound.
RunData SyntheticCrossing(double g_nm_per_m, double amplitude) {
  const RobotConfig robot;
  const double r = robot.geometry.wheel_radius_m, dt = 0.002, v = 0.010;
  const double rotor_wheel = robot.motor.rotor_inertia_kg_m2 * robot.gear_ratio * robot.gear_ratio;
  ff::Obstacle o;
  o.kind = "concave";
  o.gamma_deg = 135.0;
  o.distance_m = 0.05;
  const kin::OffsetPath path(kin::ProfileFromSpec(ff::FeedforwardController::SpecOf(o)), r);
  const kin::ConfigurationTable table =
      kin::ConfigurationTable::Build(path, robot.geometry.wheel_distance_m, 1e-4);
  RunData run;
  run.file = "synthetic";
  std::array<double, 4> previous_speed{};
  std::array<double, 4> previous_angle{};
  const int ticks = static_cast<int>(0.25 / v / dt);
  for (int k = 0; k < ticks; ++k) {
    const double t = k * dt, s = -0.08 + v * t;
    const kin::Configuration c = table.At(s);
    occ::wheel_state_t w{};
    w.utime = 1000000 + 2000 * int64_t{k};
    w.seq = k;
    for (int i = 0; i < 4; ++i) {
      // Constant until the announcement, then up to +-0.5 mm of mismatched travel.
      const double ta = 0.03 / v, phase = t > ta ? 2.0 * M_PI * 0.1 * (t - ta) : 0.0;
      const double windup =
          amplitude * (0.004 * (i + 1) + 0.01 * std::sin(phase * (1.0 + 0.3 * i)));
      w.angle_rad[i] = (IsFront(i) ? c.motor_front_rad : c.motor_rear_rad) + windup;
      w.speed_m_s[i] = k == 0 ? v : (w.angle_rad[i] - previous_angle[i]) / dt * r;
      const double accel = k == 0 ? 0.0 : (w.speed_m_s[i] - previous_speed[i]) / r / dt;
      w.torque_nm[i] = g_nm_per_m * r * windup + rotor_wheel * accel;
      w.valid[i] = true;
      previous_angle[i] = w.angle_rad[i];
      previous_speed[i] = w.speed_m_s[i];
    }
    run.wheel.push_back(w);
    occ::motor_cmd_t cmd{};
    cmd.utime = w.utime;
    cmd.seq = w.seq;
    cmd.enable = true;
    for (int i = 0; i < 4; ++i)
      cmd.velocity_rad_s[i] = robot.motor_sign[i] * v / r * robot.gear_ratio;
    run.cmd.push_back(cmd);
    if (k == static_cast<int>(0.03 / v / dt)) {  // the front is 50 mm before the edge
      occ::obstacle_t a{};
      a.utime = w.utime;
      a.source = "test";
      a.kind = o.kind;
      a.gamma_deg = o.gamma_deg;
      a.distance_m = o.distance_m;
      a.direction = 1;
      run.obstacles.push_back(a);
    }
  }
  return run;
}

TEST(CalibrationFeedback, RecoversTheFightStiffnessOfASyntheticCrossing) {
  FeedbackFitOptions o;
  o.progress = false;
  const FeedbackFit fit = FitFeedback({SyntheticCrossing(900.0, 1.0)}, RobotConfig{}, o);
  ASSERT_TRUE(fit.fitted) << fit.note;
  EXPECT_EQ(fit.crossings, 1u);
  std::printf("G %.2f (truth 900), residual RMS %.4f N m\n", fit.stiffness.value, fit.rms_nm);
  EXPECT_NEAR(fit.stiffness.value, 900.0, 900.0 * 1e-3);
  // The gains are rounded to three significant digits (FitFeedback): within half a unit
  // of the third digit, at most 0.5 % of the value (a leading 1).
  const double kp = fit.crossover_rad_s / fit.stiffness.value;
  EXPECT_NEAR(fit.kp_m_s_per_nm, kp, 5e-3 * kp);
  EXPECT_NEAR(fit.ki_m_s_per_nm_s, o.zero_rad_s * fit.kp_m_s_per_nm,
              5e-3 * o.zero_rad_s * fit.kp_m_s_per_nm);
  EXPECT_EQ(fit.kp_m_s_per_nm, std::stod(Fmt("%.3g", fit.kp_m_s_per_nm)));
  EXPECT_EQ(fit.ki_m_s_per_nm_s, std::stod(Fmt("%.3g", fit.ki_m_s_per_nm_s)));
  EXPECT_LT(fit.rms_nm, 0.01);
}

TEST(CalibrationFeedback, NoFightOrNoObstacleIsNotFittedWithTheReason) {
  FeedbackFitOptions o;
  o.progress = false;
  const FeedbackFit flat = FitFeedback({SyntheticCrossing(900.0, 0.0)}, RobotConfig{}, o);
  EXPECT_FALSE(flat.fitted);
  EXPECT_NE(flat.note.find("mismatched travel spans 0.000 mm"), std::string::npos) << flat.note;
  RunData none = SyntheticCrossing(900.0, 1.0);
  none.obstacles.clear();
  const FeedbackFit no_obstacle = FitFeedback({none}, RobotConfig{}, o);
  EXPECT_FALSE(no_obstacle.fitted);
  EXPECT_NE(no_obstacle.note.find("0 ticks of obstacle crossings"), std::string::npos)
      << no_obstacle.note;
}

TEST(CalibrationLogs, TruncatedLogNamesFileAndOffsetAndSkipBadUsesTheRest) {
  const fs::path log = WriteLog("occ_calib_trunc", false);
  const auto size = fs::file_size(log);
  fs::resize_file(log, size - 37);  // cut into the last event
  try {
    ReadRun(log.string(), {});
    FAIL() << "a truncated log was accepted";
  } catch (const LogError& e) {
    EXPECT_EQ(e.file(), log.string());
    EXPECT_GT(e.offset(), 0);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  const RunData run = ReadRun(log.string(), {true});
  EXPECT_EQ(run.motor.size(), 2999u);
  EXPECT_NE(run.damage.find("byte offset"), std::string::npos) << run.damage;
  fs::remove(log);
}

TEST(CalibrationLogs, GarbageInsideTheLogIsReportedWhereItStarts) {
  const fs::path log = WriteLog("occ_calib_garbage", false);
  std::string bytes;
  {
    std::ifstream in(log, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const size_t at = bytes.size() / 2;
  const size_t event = bytes.rfind("\xED\xA1\xDA\x01", at);  // start of the event there
  bytes[event] = 'X';                                        // break its sync word
  {
    std::ofstream out(log, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  try {
    ReadRun(log.string(), {});
    FAIL() << "a corrupt log was accepted";
  } catch (const LogError& e) {
    EXPECT_EQ(e.offset(), static_cast<int64_t>(event)) << e.what();
    EXPECT_NE(std::string(e.what()).find("corrupt"), std::string::npos) << e.what();
  }
  fs::remove(log);
}

TEST(CalibrationLogs, TypeMismatchAndMissingChannelAreClearErrors) {
  const fs::path path = fs::temp_directory_path() / ("occ_calib_type" + std::to_string(getpid()));
  {
    LogWriter log(path.string());
    log.Write("OCC_MOTOR_STATE", 0, occ::wheel_state_t{});  // the wrong type on this channel
  }
  try {
    ReadRun(path.string(), {true});
    FAIL() << "a type mismatch was accepted";
  } catch (const LogError& e) {
    EXPECT_NE(std::string(e.what()).find("does not decode as motor_state_t"), std::string::npos)
        << e.what();
  }
  {
    LogWriter log(path.string());  // a log without OCC_MOTOR_STATE
    log.Write("OCC_WHEEL_STATE", 0, occ::wheel_state_t{});
  }
  try {
    ReadRun(path.string(), {});
    FAIL() << "a log without motor ticks was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no OCC_MOTOR_STATE"), std::string::npos) << e.what();
  }
  fs::remove(path);
}

}  // namespace
}  // namespace occ::calib
