#pragma once
// Constructed ground truth for the wave fit: lab-frame marker tracks of a core::BodyWave body
// swimming forward at v_x = η v_w, optionally rotated to a heading and offset, with Gaussian
// noise. Shared by tests/tracking and bench/tracking.
#include <cmath>
#include <random>

#include "core/body_wave.hpp"
#include "core/marker_tracks.hpp"

namespace scincus::testing {

struct SyntheticWave {
  double length_m = 0.10;  // body length L
  double a_over_lambda = 0.2;
  double xi = 1.0;  // waves on the body
  double f_hz = 2.0;
  double eta = 0.5;
  double fps = 250.0;
  int frames = 500;
  int markers = 10;
  double first_s_fraction = 0.05;  // markers from this fraction of L ...
  double last_s_fraction = 0.95;   // ... to this one, evenly spaced
  double heading_rad = 0.3;        // direction of travel in the lab frame
  double noise_m = 5e-5;           // Gaussian noise on each coordinate
  double time_offset_s = 0.0;
  unsigned seed = 1;
};

struct SyntheticTruth {
  double amplitude_m, lambda_m, f_hz, v_w_m_s, v_x_m_s, eta, a_over_lambda;
};

inline SyntheticTruth truth_of(const SyntheticWave& spec) {
  const core::BodyWave body(spec.length_m, spec.a_over_lambda, spec.xi, spec.f_hz);
  const double v_w = body.wave_speed_m_s();
  return {body.amplitude_m(), body.lambda_m(), spec.f_hz,         v_w,
          spec.eta * v_w,     spec.eta,        spec.a_over_lambda};
}

inline core::MarkerTracks make_tracks(const SyntheticWave& spec) {
  const core::BodyWave body(spec.length_m, spec.a_over_lambda, spec.xi, spec.f_hz);
  const double v_x = spec.eta * body.wave_speed_m_s();
  std::mt19937 rng(spec.seed);
  std::normal_distribution<double> noise(0.0, spec.noise_m);
  core::MarkerTracks tracks;
  tracks.resize(spec.frames, spec.markers);
  tracks.fps = spec.fps;
  tracks.time_offset_s = spec.time_offset_s;
  tracks.method = "synthetic";
  const double c = std::cos(spec.heading_rad), s = std::sin(spec.heading_rad);
  for (int f = 0; f < spec.frames; ++f) {
    const double t = f / spec.fps;
    for (int m = 0; m < spec.markers; ++m) {
      const double fraction =
          spec.markers == 1
              ? spec.first_s_fraction
              : spec.first_s_fraction +
                    (spec.last_s_fraction - spec.first_s_fraction) * m / (spec.markers - 1);
      const Eigen::Vector2d p = body.midline(fraction * spec.length_m, t);
      const double x = p.x() + v_x * t, y = p.y();
      tracks.x_m(f, m) = 0.02 + c * x - s * y + noise(rng);
      tracks.y_m(f, m) = -0.01 + s * x + c * y + noise(rng);
      tracks.quality(f, m) = 1.0f;
    }
  }
  return tracks;
}

}  // namespace scincus::testing
