#pragma once
// Closed-form references for the travelling sine wave y = A sin(k x), k = 2π/λ, used to check
// core::BodyWave independently of its Fourier arc-length series.
#include <cmath>
#include <numbers>

namespace scincus::reference {

// Arc length of one wavelength over λ: (2/π) √(1 + a²) E(m), a = 2π A/λ, with the complete elliptic
// integral of the second kind E of modulus m = a / √(1 + a²) (std::comp_ellint_2 takes the modulus).
inline double sine_arc_per_wavelength(double a_over_lambda) {
  const double a = 2.0 * std::numbers::pi * a_over_lambda;
  const double modulus = a / std::sqrt(1.0 + a * a);
  return 2.0 / std::numbers::pi * std::sqrt(1.0 + a * a) * std::comp_ellint_2(modulus);
}

// Signed curvature of y = A sin(k x + phase), κ = y'' / (1 + y'²)^{3/2}.
inline double sine_curvature(double amplitude, double k, double x, double phase) {
  const double slope = amplitude * k * std::cos(k * x + phase);
  const double second = -amplitude * k * k * std::sin(k * x + phase);
  return second / std::pow(1.0 + slope * slope, 1.5);
}

}  // namespace scincus::reference
