// Pieces both fits share: the fitted parameters' table rows, residual statistics and the
// solver's progress line.
#pragma once

#include <ceres/iteration_callback.h>
#include <ceres/problem.h>

#include <string>
#include <vector>

namespace occ::calib {

// One fitted constant: its key in the calibration file, the unit the solver works in and
// its bounds. The solver works in units that make every parameter of order 1; everything
// that scales, bounds or names a fitted constant reads its row (motor_fit.h's
// kFittedParams, feedback_fit.h's kStiffnessParam).
struct ParamSpec {
  const char* key;
  double si_per_unit;   // SI value = solver value * si_per_unit (a power of ten)
  double lower, upper;  // bounds: multiples of the nominal value if `relative`, else SI
  bool relative;
  // Solver units per SI unit: 1 / si_per_unit, which rounds to the power of ten exactly.
  constexpr double unit_per_si() const { return 1.0 / si_per_unit; }
  constexpr double ToSolver(double si) const { return si * unit_per_si(); }
  constexpr double ToSi(double solver) const { return solver * si_per_unit; }
  // A bound in solver units: the bound's factor is converted first, so that the factor
  // is an exact power of ten times the row's.
  constexpr double SolverBound(double bound, double nominal_si) const {
    return (relative ? nominal_si : 1.0) * (bound * unit_per_si());
  }
};

// Sets the row's bounds on parameter block `p` (one value) if the problem has it.
void SetBounds(ceres::Problem* problem, double* p, const ParamSpec& spec, double nominal_si);

double Rms(const std::vector<double>& v);

// One residual of a Ceres functor (the one definition of its model) at the given
// parameter blocks: for the residual RMS, the second pass's weights and the report.
template <class Functor, class... Params>
double Evaluate(const Functor& f, const Params&... params) {
  double residual = 0.0;
  f(&params..., &residual);
  return residual;
}

// Integrated autocorrelation time of a residual series (Sokal's automatic window): the
// factor by which correlated residuals shrink the effective number of samples. The
// covariance assumes independent residuals; sigmas are scaled by its square root.
double AutocorrelationTime(const std::vector<double>& r);

// printf-style formatting of one or two numbers into a note.
std::string Fmt(const char* format, double a, double b = 0.0);

// "[calibrate] LABEL: iteration N, cost C, change D" on stderr per solver iteration.
class Progress : public ceres::IterationCallback {
 public:
  Progress(std::string label, bool enabled) : label_(std::move(label)), enabled_(enabled) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override;

 private:
  std::string label_;
  bool enabled_;
};

}  // namespace occ::calib
