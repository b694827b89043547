#pragma once
// Constructed ground truth for the neuromech tests: a travelling-wave body (core::BodyWave), its
// curvature sampled like a video, and the exact times of maximal convexity found by a dense
// golden-section search on the analytic curvature (an implementation independent of the
// three-sample parabola the library uses).
#include <cmath>
#include <vector>

#include "core/body_wave.hpp"
#include "core/field.hpp"
#include "core/side.hpp"

namespace scincus::neuromech::testing {

struct Trial {
  double length_m = 0.16;
  double svl_m = 0.09;
  double f_hz = 3.0;
  double fps = 250.0;
  double duration_s = 2.0;
  core::BodyWave wave{0.16, 0.2, 1.0, 3.0};

  double period() const { return 1.0 / f_hz; }

  core::Field curvature(int positions = 41) const {
    core::Field field;
    field.name = "curvature";
    field.units = "1/m";
    field.sign_convention = core::kCurvatureSign;
    const int frames = int(std::lround(duration_s * fps));
    for (int i = 0; i < frames; ++i) field.times_s.push_back(i / fps);
    for (int j = 0; j < positions; ++j)
      field.positions_s_m.push_back(length_m * j / (positions - 1));
    field.values.resize(frames, positions);
    for (int i = 0; i < frames; ++i) {
      for (int j = 0; j < positions; ++j) {
        field.values(i, j) =
            wave.curvature(field.positions_s_m[std::size_t(j)], field.times_s[std::size_t(i)]);
      }
    }
    return field;
  }

  // Exact maximal-convexity time of `side` at s nearest to t_guess.
  double exact_max_convex(double s_m, core::Side side, double t_guess) const {
    const double convex = -core::concave_sign(side);
    auto g = [&](double t) { return convex * wave.curvature(s_m, t); };
    // Coarse scan of one period around the guess, then golden-section refinement.
    const double T = period();
    double best = t_guess, best_value = -1e300;
    for (int k = -500; k <= 500; ++k) {
      const double t = t_guess + 0.5 * T * k / 500.0;
      if (g(t) > best_value) {
        best_value = g(t);
        best = t;
      }
    }
    double a = best - T / 1000.0, b = best + T / 1000.0;
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int it = 0; it < 100; ++it) {
      const double c = b - r * (b - a), d = a + r * (b - a);
      if (g(c) > g(d))
        b = d;
      else
        a = c;
    }
    return 0.5 * (a + b);
  }
};

}  // namespace scincus::neuromech::testing
