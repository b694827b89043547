#include "neuromech/regression.hpp"

#include <cmath>

#include "core/error.hpp"

namespace scincus::neuromech {

double student_t975(int dof) {
  static const double table[] = {0,     12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365,
                                 2.306, 2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
                                 2.120, 2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069,
                                 2.064, 2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof <= 0) return std::numeric_limits<double>::quiet_NaN();
  if (dof <= 30) return table[dof];
  return 1.959964 + 2.4 / dof;
}

double LinearFit::band_half_width(double x) const {
  if (n < 3 || !(sxx > 0)) return std::numeric_limits<double>::quiet_NaN();
  return t95 * residual_sd * std::sqrt(1.0 / n + (x - mean_x) * (x - mean_x) / sxx);
}

LinearFit linear_fit(const std::vector<double>& x_in, const std::vector<double>& y_in,
                     const char* what) {
  std::vector<double> x, y;
  for (std::size_t i = 0; i < x_in.size() && i < y_in.size(); ++i) {
    if (std::isfinite(x_in[i]) && std::isfinite(y_in[i])) {
      x.push_back(x_in[i]);
      y.push_back(y_in[i]);
    }
  }
  LinearFit fit;
  fit.n = int(x.size());
  if (fit.n < 3) {
    throw core::SolveError("", what, std::to_string(fit.n) + " points",
                           "at least 3 for a line with a confidence band");
  }
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= fit.n;
  my /= fit.n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (!(sxx > 0))
    throw core::SolveError("", what, "one distinct x", "at least 2 distinct x values");
  const double b = sxy / sxx, a = my - b * mx;
  double sse = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sse += std::pow(y[i] - a - b * x[i], 2);
  fit.residual_sd = std::sqrt(sse / (fit.n - 2));
  fit.slope = {b, fit.residual_sd / std::sqrt(sxx)};
  fit.intercept = {a, fit.residual_sd * std::sqrt(1.0 / fit.n + mx * mx / sxx)};
  fit.mean_x = mx;
  fit.sxx = sxx;
  fit.t95 = student_t975(fit.n - 2);
  return fit;
}

}  // namespace scincus::neuromech
