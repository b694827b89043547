#include "tracking/curvature.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/error.hpp"
#include "core/trial_file.hpp"

namespace scincus::tracking {
namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();

// Cubic smoothing spline (Reinsch 1967; Green & Silverman 1994, §2.3) through (s_i, v_i):
// minimizes Σ (v_i − g(s_i))² + p ∫ g''² ds. Returns the fitted values g_i and second
// derivatives γ_i at the knots (natural: γ = 0 at both ends); p = 0 interpolates.
struct SplineKnots {
  std::vector<double> s, g, gamma;
};

SplineKnots smoothing_spline(const std::vector<double>& s, const std::vector<double>& v, double p) {
  const int n = int(s.size());
  SplineKnots knots{s, v, std::vector<double>(std::size_t(n), 0.0)};
  if (n < 3) return knots;
  std::vector<double> h(std::size_t(n - 1));
  for (int i = 0; i + 1 < n; ++i) h[std::size_t(i)] = s[std::size_t(i + 1)] - s[std::size_t(i)];
  // Q (n × (n−2)) and R ((n−2) × (n−2)) of Green & Silverman.
  const int m = n - 2;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, m), R = Eigen::MatrixXd::Zero(m, m);
  for (int j = 0; j < m; ++j) {
    const double h0 = h[std::size_t(j)], h1 = h[std::size_t(j + 1)];
    Q(j, j) = 1.0 / h0;
    Q(j + 1, j) = -1.0 / h0 - 1.0 / h1;
    Q(j + 2, j) = 1.0 / h1;
    R(j, j) = (h0 + h1) / 3.0;
    if (j + 1 < m) R(j, j + 1) = R(j + 1, j) = h1 / 6.0;
  }
  const Eigen::Map<const Eigen::VectorXd> y(v.data(), n);
  const Eigen::MatrixXd system = R + p * Q.transpose() * Q;
  const Eigen::VectorXd gamma = system.ldlt().solve(Q.transpose() * y);
  const Eigen::VectorXd g = y - p * Q * gamma;
  for (int i = 0; i < n; ++i) knots.g[std::size_t(i)] = g(i);
  for (int j = 0; j < m; ++j) knots.gamma[std::size_t(j + 1)] = gamma(j);
  return knots;
}

// First and second derivative of the spline at s (inside the knots' span).
void spline_derivatives(const SplineKnots& k, double s, double* d1, double* d2) {
  const int n = int(k.s.size());
  int i = 0;
  while (i + 2 < n && s > k.s[std::size_t(i + 1)]) ++i;
  const double h = k.s[std::size_t(i + 1)] - k.s[std::size_t(i)];
  const double a = (k.s[std::size_t(i + 1)] - s) / h, b = (s - k.s[std::size_t(i)]) / h;
  const double g0 = k.g[std::size_t(i)], g1 = k.g[std::size_t(i + 1)];
  const double c0 = k.gamma[std::size_t(i)], c1 = k.gamma[std::size_t(i + 1)];
  // g(s) = a g0 + b g1 + h²/6 [(a³ − a) c0 + (b³ − b) c1]
  *d1 = (g1 - g0) / h + h / 6.0 * (-(3.0 * a * a - 1.0) * c0 + (3.0 * b * b - 1.0) * c1);
  *d2 = a * c0 + b * c1;
}

}  // namespace

core::Field body_curvature(const core::MarkerTracks& tracks, const CurvatureOptions& options,
                           RepresentationChoice* choice) {
  validate(options, tracks.markers());
  if (options.representation == "natural") return spline_curvature(tracks, options);
  CurvatureOptions midline = options;
  if (options.representation == "auto") {
    const RepresentationChoice chosen = choose_representation(tracks, options);
    midline.representation = chosen.representation;
    if (choice) *choice = chosen;
  }
  return midline_curvature(tracks, midline);
}

core::Field spline_curvature(const core::MarkerTracks& tracks, const CurvatureOptions& options) {
  CurvatureOptions natural = options;
  natural.representation = "natural";
  validate(natural, tracks.markers());
  const bool known_s = !options.marker_positions_s_m.empty();
  core::Field field;
  field.name = "curvature";
  field.units = "1/m";
  field.sign_convention = core::kCurvatureSign;
  // Default positions: the markers' mean body positions.
  std::vector<double> mean_s(std::size_t(tracks.markers()), 0.0);
  std::vector<int> mean_n(std::size_t(tracks.markers()), 0);
  std::vector<std::vector<double>> frame_s(std::size_t(tracks.frames()));
  for (int f = 0; f < tracks.frames(); ++f) {
    auto& s = frame_s[std::size_t(f)];
    s.assign(std::size_t(tracks.markers()), kNan);
    double along = 0.0;
    int previous = -1;
    for (int m = 0; m < tracks.markers(); ++m) {
      if (!tracks.present(f, m)) continue;
      if (known_s) {
        s[std::size_t(m)] = options.marker_positions_s_m[std::size_t(m)];
      } else {
        if (previous >= 0) {
          along += std::hypot(tracks.x_m(f, m) - tracks.x_m(f, previous),
                              tracks.y_m(f, m) - tracks.y_m(f, previous));
        }
        // s from marker 0: only frames where marker 0 is present anchor the chord length.
        s[std::size_t(m)] = tracks.present(f, 0) ? along : kNan;
      }
      previous = m;
      if (std::isfinite(s[std::size_t(m)])) {
        mean_s[std::size_t(m)] += s[std::size_t(m)];
        ++mean_n[std::size_t(m)];
      }
    }
  }
  field.positions_s_m = options.positions_s_m;
  if (field.positions_s_m.empty()) {
    for (int m = 0; m < tracks.markers(); ++m) {
      field.positions_s_m.push_back(
          mean_n[std::size_t(m)] ? mean_s[std::size_t(m)] / mean_n[std::size_t(m)] : kNan);
    }
  }
  field.times_s.resize(std::size_t(tracks.frames()));
  field.values = core::RowMatrix::Constant(tracks.frames(), int(field.positions_s_m.size()), kNan);
  for (int f = 0; f < tracks.frames(); ++f) {
    field.times_s[std::size_t(f)] = tracks.time_s(f);
    std::vector<double> s, x, y;
    for (int m = 0; m < tracks.markers(); ++m) {
      const double sm = frame_s[std::size_t(f)][std::size_t(m)];
      if (!std::isfinite(sm)) continue;
      s.push_back(sm);
      x.push_back(tracks.x_m(f, m));
      y.push_back(tracks.y_m(f, m));
    }
    if (int(s.size()) < options.min_markers) continue;
    bool increasing = true;
    for (std::size_t i = 1; i < s.size(); ++i) increasing = increasing && s[i] > s[i - 1];
    if (!increasing) continue;  // coincident markers: no curvature in this frame
    double spacing = (s.back() - s.front()) / double(s.size() - 1);
    const double p = options.smoothing * spacing * spacing * spacing;
    const SplineKnots kx = smoothing_spline(s, x, p), ky = smoothing_spline(s, y, p);
    for (std::size_t j = 0; j < field.positions_s_m.size(); ++j) {
      const double at = field.positions_s_m[j];
      if (!(at >= s.front() - 1e-12 && at <= s.back() + 1e-12)) continue;
      double x1, x2, y1, y2;
      spline_derivatives(kx, at, &x1, &x2);
      spline_derivatives(ky, at, &y1, &y2);
      // Signed curvature along the headward direction (decreasing s): a left turn is positive,
      // docs/DESIGN.md §3's convention and core::BodyWave::curvature's.
      const double speed2 = x1 * x1 + y1 * y1;
      field.values(f, Eigen::Index(j)) = (y1 * x2 - x1 * y2) / std::pow(speed2, 1.5);
    }
  }
  return field;
}

core::Field segment_angles(const core::MarkerTracks& tracks) {
  core::Field field;
  field.name = "segment_angle";
  field.units = "rad";
  field.sign_convention =
      std::string(core::kCurvatureSign) + "; turning angle between consecutive marker segments";
  const int interior = std::max(0, tracks.markers() - 2);
  field.values = core::RowMatrix::Constant(tracks.frames(), interior, kNan);
  field.times_s.resize(std::size_t(tracks.frames()));
  std::vector<double> position_sum(std::size_t(interior), 0.0);
  std::vector<int> position_n(std::size_t(interior), 0);
  for (int f = 0; f < tracks.frames(); ++f) {
    field.times_s[std::size_t(f)] = tracks.time_s(f);
    bool all = true;
    double along = 0.0;
    for (int m = 0; m < tracks.markers(); ++m) all = all && tracks.present(f, m);
    for (int i = 1; i + 1 < tracks.markers(); ++i) {
      if (!tracks.present(f, i - 1) || !tracks.present(f, i) || !tracks.present(f, i + 1)) continue;
      // Walking headward: from marker i+1 to i to i−1; a left turn is positive.
      const double ax = tracks.x_m(f, i) - tracks.x_m(f, i + 1);
      const double ay = tracks.y_m(f, i) - tracks.y_m(f, i + 1);
      const double bx = tracks.x_m(f, i - 1) - tracks.x_m(f, i);
      const double by = tracks.y_m(f, i - 1) - tracks.y_m(f, i);
      field.values(f, i - 1) = std::atan2(ax * by - ay * bx, ax * bx + ay * by);
    }
    if (all) {
      for (int i = 1; i + 1 < tracks.markers(); ++i) {
        along += std::hypot(tracks.x_m(f, i) - tracks.x_m(f, i - 1),
                            tracks.y_m(f, i) - tracks.y_m(f, i - 1));
        position_sum[std::size_t(i - 1)] += along;
        ++position_n[std::size_t(i - 1)];
      }
    }
  }
  for (int i = 0; i < interior; ++i) {
    field.positions_s_m.push_back(position_n[std::size_t(i)]
                                      ? position_sum[std::size_t(i)] / position_n[std::size_t(i)]
                                      : kNan);
  }
  return field;
}

void write_curvature(core::Hdf5File& file, const core::Field& curvature,
                     const core::Field& segment_angle) {
  core::write_field(file, core::trial_paths::kKinematics, curvature);
  core::write_field(file, std::string(core::trial_paths::kKinematics) + "/segment_angle",
                    segment_angle);
}

}  // namespace scincus::tracking
