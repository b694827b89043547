#include "tracking/spot_profile.hpp"

#include <algorithm>
#include <cmath>

namespace scincus::tracking {
namespace {

// I₀(x) e^(−x) and I₁(x) e^(−x) / x, x ≥ 0: the exponentially scaled Bessel functions (I₀ alone
// overflows at a sharp edge), by the polynomial approximations of Abramowitz & Stegun 9.8.1–9.8.4
// (relative error < 2e-7).
double i0_scaled(double x) {
  if (x < 3.75) {
    const double t = (x / 3.75) * (x / 3.75);
    return std::exp(-x) *
           (1.0 + t * (3.5156229 +
                       t * (3.0899424 +
                            t * (1.2067492 + t * (0.2659732 + t * (0.0360768 + t * 0.0045813))))));
  }
  const double t = 3.75 / x;
  return (0.39894228 +
          t * (0.01328592 +
               t * (0.00225319 +
                    t * (-0.00157565 +
                         t * (0.00916281 +
                              t * (-0.02057706 +
                                   t * (0.02635537 + t * (-0.01647633 + t * 0.00392377)))))))) /
         std::sqrt(x);
}

double i1_scaled_over_x(double x) {
  if (x < 3.75) {
    const double t = (x / 3.75) * (x / 3.75);
    return std::exp(-x) *
           (0.5 +
            t * (0.87890594 +
                 t * (0.51498869 +
                      t * (0.15084934 + t * (0.02658733 + t * (0.00301532 + t * 0.00032411))))));
  }
  const double t = 3.75 / x;
  return (0.39894228 +
          t * (-0.03988024 +
               t * (-0.00362018 +
                    t * (0.00163801 +
                         t * (-0.01031555 +
                              t * (0.02282967 +
                                   t * (-0.02895312 + t * (0.01787654 - t * 0.00420059)))))))) /
         (x * std::sqrt(x));
}

// The blurred disc at ρ and its slope −p′(ρ) / ρ, by the radial integral (Simpson's rule). With
// x = r ρ / s², ∂/∂ρ of e^(−ρ²/2s²) I₀(x) is e^(−ρ²/2s²) (ρ / s²) [(r² / s²) I₁(x) / x − I₀(x)].
void blurred_disc(double rho, double radius, double s, double& value, double& slope) {
  // Even, at most s / 4 apart (the integrand's narrowest feature is the blur's s): error < 1e-4.
  const int intervals = std::max(16, 2 * int(std::ceil(2.0 * radius / s)));
  const double h = radius / intervals, inv_s2 = 1.0 / (s * s);
  double sum = 0.0, sum_slope = 0.0;
  for (int i = 0; i <= intervals; ++i) {
    const double r = i * h, x = r * rho * inv_s2;
    const double e = r * inv_s2 * std::exp(-0.5 * (r - rho) * (r - rho) * inv_s2);
    const double weight = i == 0 || i == intervals ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += weight * e * i0_scaled(x);
    sum_slope += weight * e * inv_s2 * (i0_scaled(x) - r * r * inv_s2 * i1_scaled_over_x(x));
  }
  value = sum * h / 3.0;
  slope = sum_slope * h / 3.0;
}

}  // namespace

SpotProfile::SpotProfile(double radius_px, double edge_sigma_px, double reach_px)
    : edge_sigma_px_(edge_sigma_px) {
  const auto count = std::size_t(reach_px * reach_px * kInverseStep) + 2;
  limit_ = double(count - 2) / kInverseStep;
  value_.resize(count);
  slope_.resize(count);
  // Beyond R + 8 s the spot is below 1e-15 of its depth: zero there.
  const double zero_beyond = (radius_px + 8 * edge_sigma_px) * (radius_px + 8 * edge_sigma_px);
  for (std::size_t k = 0; k < count; ++k) {
    double value = 0.0, slope = 0.0;
    if (double(k) / kInverseStep > zero_beyond) {
      value_[k] = slope_[k] = 0.0f;
      continue;
    }
    blurred_disc(std::sqrt(double(k) / kInverseStep), radius_px, edge_sigma_px, value, slope);
    value_[k] = float(value);
    slope_[k] = float(slope);
  }
}

}  // namespace scincus::tracking
