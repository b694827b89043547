#include "dem/robot_wave.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/units.hpp"

namespace scincus::dem {

namespace {

constexpr int kPhases = 64;
constexpr double kMaxAngle = 2.0;  // rad; beyond it a one-wave serpenoid nearly touches itself

struct Extent {
  double lambda_over_length = 0.0, a_over_lambda = 0.0;
};

// The joint points of a unit-length body at each of kPhases phases, measured in the frame of the
// mean segment direction (the body frame dem/swimmer.cpp also uses).
Extent measure(int n, double xi, double beta0) {
  double along = 0.0, across = 0.0;
  std::vector<double> phi(static_cast<std::size_t>(n));
  for (int q = 0; q < kPhases; ++q) {
    robot_segment_directions(beta0, xi, core::kTwoPi * q / kPhases, phi);
    double mean = 0.0;
    for (double a : phi) mean += a;
    mean /= n;
    double x = 0.0, y = 0.0, y_min = 0.0, y_max = 0.0;
    for (double a : phi) {
      x += std::cos(a - mean) / n;
      y += std::sin(a - mean) / n;
      y_min = std::min(y_min, y);
      y_max = std::max(y_max, y);
    }
    along += x / kPhases;
    across += 0.5 * (y_max - y_min) / kPhases;
  }
  const double lambda = along / xi;
  return {lambda, across / lambda};
}

}  // namespace

void robot_segment_directions(double beta0_rad, double xi, double phase, std::vector<double>& phi) {
  const int n = int(phi.size());
  if (n == 0) return;
  phi[0] = 0.0;
  for (int i = 1; i < n; ++i) {
    phi[std::size_t(i)] =
        phi[std::size_t(i - 1)] + beta0_rad * xi * std::sin(core::kTwoPi * xi * i / n - phase);
  }
}

RobotWave robot_wave(int segments, double xi, double a_over_lambda, double beta0_rad) {
  // β0 = 2 θmax sin(πξ/N) / ξ: the joint angle of neighbouring segments whose directions are
  // θmax sin(·) a phase 2πξ/N apart.
  const double per_angle = 2.0 * std::sin(core::kPi * xi / segments) / xi;
  double theta = beta0_rad / per_angle;
  if (beta0_rad <= 0.0 && a_over_lambda > 0.0) {
    double lo = 0.0, hi = kMaxAngle;
    const double reachable = measure(segments, xi, hi * per_angle).a_over_lambda;
    if (reachable < a_over_lambda)
      throw core::InputError("", "swimmer.a_over_lambda", core::format_value(a_over_lambda),
                             "at most " + core::format_value(reachable) +
                                 " for the robot form (a serpenoid short of self-contact)");
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (measure(segments, xi, mid * per_angle).a_over_lambda < a_over_lambda ? lo : hi) = mid;
    }
    theta = 0.5 * (lo + hi);
  }
  const Extent e = measure(segments, xi, theta * per_angle);
  return {theta * per_angle, theta, e.lambda_over_length, e.a_over_lambda};
}

}  // namespace scincus::dem
