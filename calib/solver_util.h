// Pieces both fits share: residual statistics and the solver's progress line.
#pragma once

#include <ceres/iteration_callback.h>

#include <string>
#include <vector>

namespace occ::calib {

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
