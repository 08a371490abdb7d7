#include "calib/solver_util.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace occ::calib {

void SetBounds(ceres::Problem* problem, double* p, const ParamSpec& spec, double nominal_si) {
  if (!problem->HasParameterBlock(p)) return;
  problem->SetParameterLowerBound(p, 0, spec.SolverBound(spec.lower, nominal_si));
  problem->SetParameterUpperBound(p, 0, spec.SolverBound(spec.upper, nominal_si));
}

double Rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / v.size());
}

double AutocorrelationTime(const std::vector<double>& r) {
  const size_t n = r.size();
  if (n < 20) return 1.0;
  double mean = 0.0;
  for (double x : r) mean += x / n;
  double c0 = 0.0;
  for (double x : r) c0 += (x - mean) * (x - mean);
  if (!(c0 > 0.0)) return 1.0;
  double tau = 1.0;
  const size_t max_lag = std::min<size_t>(n / 4, 2000);
  for (size_t lag = 1; lag <= max_lag; ++lag) {
    double c = 0.0;
    for (size_t k = 0; k + lag < n; ++k) c += (r[k] - mean) * (r[k + lag] - mean);
    tau += 2.0 * c / c0;
    if (lag >= 5.0 * tau) break;
  }
  return std::max(1.0, tau);
}

std::string Fmt(const char* format, double a, double b) {
  char buf[200];
  std::snprintf(buf, sizeof buf, format, a, b);
  return buf;
}

ceres::CallbackReturnType Progress::operator()(const ceres::IterationSummary& s) {
  if (enabled_) {
    std::fprintf(stderr, "[calibrate] %s: iteration %d, cost %.6g, change %.3g\n", label_.c_str(),
                 s.iteration, s.cost, s.cost_change);
  }
  return ceres::SOLVER_CONTINUE;
}

}  // namespace occ::calib
