// End to end for the feedback gain: an uncontrolled run over the reference track recorded
// in the simulator through the launcher's sim graph, occ_calibrate on its log, then
//  - a sweep of the feedback gain on the reference track (in-process composition of the
//    real stages; kp on a grid, ki = z kp with the file's PI zero, four seeds): the
//    fitted kp must be within 20 % of the best the sweep finds (calib/README.md defines
//    "best": the vertex of a parabola in log kp through the grid points within 5 % of the
//    lowest summed edge peak, the flat optimum's middle rather than its noisiest point);
//  - the feedback with the fitted kp, ki and margin must meet the targets that
//    test/feedback/feedback_targets_test.cc asserts for the configured gains (horizontal
//    and driving down the wall; the limits at the third edge and at the apex
//    driving up are stated there).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "../feedback/targets.h"
#include "feedback/feedback_config.h"
#include "record_and_calibrate.h"

namespace occ::compose {
namespace {

using namespace targets;  // NOLINT: the shared run helpers and track names
namespace fs = std::filesystem;

// The sweep's best gain (file comment): vertex of a least-squares parabola in log kp over
// the points within 5 % of the minimum; the arg-min if that parabola is not convex.
double SweepBest(const std::vector<double>& kp, const std::vector<double>& metric) {
  size_t best = 0;
  for (size_t i = 1; i < kp.size(); ++i) best = metric[i] < metric[best] ? i : best;
  std::vector<size_t> near;
  for (size_t i = 0; i < kp.size(); ++i) {
    if (metric[i] <= 1.05 * metric[best]) near.push_back(i);
  }
  if (near.size() < 3) return kp[best];
  Eigen::MatrixXd a(near.size(), 3);
  Eigen::VectorXd b(near.size());
  for (size_t k = 0; k < near.size(); ++k) {
    const double x = std::log(kp[near[k]]);
    a.row(k) << x * x, x, 1.0;
    b(k) = metric[near[k]];
  }
  const Eigen::Vector3d c = a.colPivHouseholderQr().solve(b);
  if (!(c(0) > 0.0)) return kp[best];
  return std::exp(-c(1) / (2.0 * c(0)));
}

double SummedEdgePeaks(const RunResult& r) {
  double sum = 0.0;
  for (const EdgeResult& e : r.edges) sum += e.measures ? e.measures->edge_peak_nm : NAN;
  return sum;
}

TEST(FeedbackCalibrationInTheSimulator, FittedGainIsNearTheSweepBestAndMeetsTheTargets) {
  const fs::path dir = calib::e2e::FreshDir("occ_calib_fb_");
  // The reference track (the graph's default), 10 mm/s. The recording is deterministic
  // (lockstep); OCC_CALIB_RECORD_SEED=N records with the simulator's seed N instead of the
  // graph's 1 (other sensor noise and motor spread: another recording of a sibling robot;
  // the runs below keep seed 1).
  const char* seed = std::getenv("OCC_CALIB_RECORD_SEED");
  const std::string sets = seed != nullptr ? std::string(" --set SEED=") + seed : "";
  std::printf("recording seed %s\n", seed != nullptr ? seed : "1 (graph default)");
  fs::path out;
  ASSERT_NO_FATAL_FAILURE(calib::e2e::RecordAndCalibrate(dir, sets, &out));
  const YAML::Node fb = YAML::LoadFile(out.string())["feedback"];
  ASSERT_TRUE(fb.IsMap()) << out << " has no feedback: section";
  const double zero = fb["model"]["zero_rad_s"].as<double>();
  feedback::Config fitted = LoadComposeConfig(".", kHorizontal, FbDefault()).feedback;
  feedback::ApplyCalibration(out.string(), &fitted);
  std::printf("fitted: G %.1f +- %.1f N m per m, kp %.5f, ki %.4f, margin %.4f N m\n",
              fb["fit"]["fight_stiffness_nm_per_m"]["value"].as<double>(),
              fb["fit"]["fight_stiffness_nm_per_m"]["sigma"].as<double>(), fitted.kp_m_s_per_nm,
              fitted.ki_m_s_per_nm_s, fitted.margin_nm);
  EXPECT_NEAR(fitted.ki_m_s_per_nm_s, zero * fitted.kp_m_s_per_nm, 1e-6);

  // The sweep: the gain scales kp and ki together (the PI zero stays the file's).
  const std::vector<double> grid = {0.0075, 0.01,   0.0125, 0.015, 0.0175, 0.02, 0.0225,
                                    0.025,  0.0275, 0.03,   0.035, 0.04,   0.045};
  std::vector<double> metric;
  for (double kp : grid) {
    double sum = 0.0;
    for (uint64_t seed = 1; seed <= 4; ++seed) {
      const RunResult r = RunMode(
          kHorizontal, FbDefault(),
          [&](ComposeConfig* c) {
            c->sim.seed = seed;
            c->feedback.kp_m_s_per_nm = kp;
            c->feedback.ki_m_s_per_nm_s = zero * kp;
            c->feedback.margin_nm = fitted.margin_nm;
          },
          false);
      sum += SummedEdgePeaks(r) / 4.0;
    }
    metric.push_back(sum);
    std::printf("sweep kp %.4f: summed edge peaks %.4f N m (mean of 4 seeds)\n", kp, sum);
  }
  const double best = SweepBest(grid, metric);
  std::printf("sweep best kp %.5f, fitted %.5f (%+.1f %%)\n", best, fitted.kp_m_s_per_nm,
              100.0 * (fitted.kp_m_s_per_nm / best - 1.0));
  EXPECT_NEAR(fitted.kp_m_s_per_nm, best, 0.2 * best);

  // The targets with the fitted gains (feedback_targets_test asserts them for the config's).
  const Edit with_fit = [&](ComposeConfig* c) { c->feedback = fitted; };
  {
    const RunResult none = RunMode(kHorizontal, Uncontrolled());
    const RunResult fbr = RunMode(kHorizontal, FbDefault(), with_fit);
    const RunResult fffb = RunMode(kHorizontal, FfFb(), with_fit);
    for (int i : {kConcave1, kApex}) {
      EXPECT_GE(PeakReduction(fbr, none, i), 0.60) << "horizontal edge " << i;
      EXPECT_GE(FightReduction(fbr, none, i), 0.80) << "horizontal edge " << i;
      EXPECT_GE(PeakReduction(fffb, none, i), 0.75) << "horizontal ff+fb edge " << i;
      EXPECT_GE(FightReduction(fffb, none, i), 0.90) << "horizontal ff+fb edge " << i;
    }
    for (const auto& [name, run] : {std::pair{"fb", &fbr}, std::pair{"ff+fb", &fffb}}) {
      std::printf(
          "horizontal %s: edge peak -%.1f / -%.1f %%, fight -%.1f / -%.1f %%\n", name,
          100.0 * PeakReduction(*run, none, kConcave1), 100.0 * PeakReduction(*run, none, kApex),
          100.0 * FightReduction(*run, none, kConcave1), 100.0 * FightReduction(*run, none, kApex));
    }
    EXPECT_GE(AbsPeakReduction(fbr, none, kConcave2), 0.85);
    EXPECT_GE(AbsPeakReduction(fffb, none, kConcave2), 0.85);
    EXPECT_LE(std::abs(fbr.slip), 0.001);
    EXPECT_LE(std::abs(fffb.slip), 0.001);
  }
  {
    const RunResult none = RunMode(kDown, Uncontrolled());
    const RunResult fbr = RunMode(kDown, FbDefault(), with_fit);
    const RunResult fffb = RunMode(kDown, FfFb(), with_fit);
    for (int i : {kConcave1, kApex, kConcave2}) {
      EXPECT_GE(PeakReduction(fbr, none, i), 0.60) << "down edge " << i;
      EXPECT_GE(PeakReduction(fffb, none, i), 0.75) << "down ff+fb edge " << i;
    }
    for (int i : {kConcave1, kApex, kConcave2}) {
      EXPECT_GE(FightReduction(fbr, none, i), 0.80) << "down edge " << i;
    }
    std::printf(
        "down: edge peak -%.1f / -%.1f / -%.1f %%, fight -%.1f / -%.1f / -%.1f %%\n",
        100.0 * PeakReduction(fbr, none, kConcave1), 100.0 * PeakReduction(fbr, none, kApex),
        100.0 * PeakReduction(fbr, none, kConcave2), 100.0 * FightReduction(fbr, none, kConcave1),
        100.0 * FightReduction(fbr, none, kApex), 100.0 * FightReduction(fbr, none, kConcave2));
    EXPECT_LE(std::abs(fbr.slip), 0.001);
  }
  if (!HasFailure()) fs::remove_all(dir);  // kept on failure: the run and its logs
}

}  // namespace
}  // namespace occ::compose
