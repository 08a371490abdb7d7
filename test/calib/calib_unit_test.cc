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
#include <vector>

#include "calib/motor_fit.h"
#include "calib/run_data.h"
#include "common/lcm_log.h"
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
        0.1 * u(rng), 800.0 * u(rng), u(rng), 900.0 * u(rng), 1e-4 * u(rng), 700.0});
    ExpectJacobianMatchesNumeric(
        cost, {{13.4 + u(rng)}, {1.0 + 0.5 * u(rng)}, {1.1 + 0.5 * u(rng)}, {4.0 + u(rng)}});
  }
}

TEST(CalibrationResiduals, VanishAtTheModelsTruth) {
  const double r = 4.1, ke = 0.0134, w = 500.0, i = 0.12;
  const ElectricalResidual e{r * i + ke * w, i, w, 1.0};
  const double r_p = r, ke_p = ke * 1e3;
  double res = 1.0;
  e(&r_p, &ke_p, &res);
  EXPECT_NEAR(res, 0.0, 1e-12);
  const double b = 1e-6, tc = 1.1e-3, j = 4e-7, a = 800.0, fight = 2e-5;
  const MechanicalResidual m{(j * a + b * w + tc * 0.99 + fight) / ke, w, 0.99, a, fight, 1.0};
  const double b_p = b * 1e6, tc_p = tc * 1e3, j_p = j * 1e7;
  m(&ke_p, &b_p, &tc_p, &j_p, &res);
  EXPECT_NEAR(res, 0.0, 1e-12);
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
      m.current_a[i] = 0.08 + 0.05 * std::sin(0.7 * k + i);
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
