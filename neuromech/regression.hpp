#pragma once
// Ordinary least squares y = a + b x with standard errors and the 95 % confidence band of the
// line, for the pooled across-trial relations (intensity versus frequency or depth, speed versus
// frequency whose slope is η).
#include <vector>

#include "core/wave.hpp"

namespace scincus::neuromech {

struct LinearFit {
  core::Estimate intercept, slope;
  int n = 0;
  double residual_sd = 0.0;
  double mean_x = 0.0, sxx = 0.0;
  double t95 = 0.0;  // Student t quantile (0.975, n − 2)
  // Half-width of the 95 % confidence band of the mean line at x.
  double band_half_width(double x) const;
  double at(double x) const { return intercept.value + slope.value * x; }
};

// Needs ≥ 3 points with ≥ 2 distinct x (SolveError naming `what` otherwise). NaN pairs are dropped.
LinearFit linear_fit(const std::vector<double>& x, const std::vector<double>& y, const char* what);

// Student t quantile at 0.975 for `dof` degrees of freedom (table to 30, then the normal limit
// with a 1/dof correction; error < 0.2 %).
double student_t975(int dof);

}  // namespace scincus::neuromech
