#include "tracking/midline_curvature.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <Eigen/Dense>

#include "core/error.hpp"
#include "core/units.hpp"

namespace scincus::tracking {
namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();

// 8-point Gauss–Legendre on [−1, 1]: exact for polynomials of degree 15; the arc-length integrand
// √(1 + Y'²) with Y' quadratic on a piece is analytic there, so the rule is accurate to rounding
// for the slopes an undulating body reaches (|Y'| ≲ 3).
constexpr std::array<double, 8> kGaussNodes = {
    -0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
    0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
constexpr std::array<double, 8> kGaussWeights = {
    0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
    0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

// Arc length of the graph Y(X) of `spline` between a and b (a ≤ b, one piece or several).
double graph_arc(const NotAKnotSpline& spline, double a, double b) {
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  double sum = 0.0;
  for (std::size_t k = 0; k < kGaussNodes.size(); ++k) {
    double y, d1, d2;
    spline.evaluate(mid + half * kGaussNodes[k], &y, &d1, &d2);
    sum += kGaussWeights[k] * std::sqrt(1.0 + d1 * d1);
  }
  return half * sum;
}

struct FrameMarkers {
  std::vector<double> s, x, y;  // present markers, snout first
};

// Heading frame of one frame's markers: the given heading, or the principal axis of the points
// oriented from the last marker toward the first.
double frame_heading(const FrameMarkers& m, double heading_rad) {
  if (std::isfinite(heading_rad)) return heading_rad;
  const auto n = double(m.x.size());
  double cx = 0.0, cy = 0.0;
  for (std::size_t i = 0; i < m.x.size(); ++i) {
    cx += m.x[i] / n;
    cy += m.y[i] / n;
  }
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < m.x.size(); ++i) {
    sxx += (m.x[i] - cx) * (m.x[i] - cx);
    syy += (m.y[i] - cy) * (m.y[i] - cy);
    sxy += (m.x[i] - cx) * (m.y[i] - cy);
  }
  double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);  // major axis of the scatter
  const double ux = std::cos(angle), uy = std::sin(angle);
  if ((m.x.front() - m.x.back()) * ux + (m.y.front() - m.y.back()) * uy < 0.0) angle += core::kPi;
  return angle;
}

// The X in [lo, hi] whose arc from hi (the snout-ward knot) along the graph is `fraction` of the
// arc from hi to lo. Newton on F(X) = arc(X, hi) − target, F' = −√(1 + Y'²); F is monotone, so
// the iterate is kept inside the piece and converges in a few steps.
double point_at_arc_fraction(const NotAKnotSpline& spline, double lo, double hi, double fraction) {
  const double target = fraction * graph_arc(spline, lo, hi);
  double x = hi - fraction * (hi - lo);
  for (int it = 0; it < 30; ++it) {
    double y, d1, d2;
    spline.evaluate(x, &y, &d1, &d2);
    const double step = (graph_arc(spline, x, hi) - target) / std::sqrt(1.0 + d1 * d1);
    x = std::clamp(x + step, lo, hi);
    if (std::abs(step) < 1e-13 * (hi - lo)) break;
  }
  return x;
}

// The markers in the heading frame as graph knots, X increasing (the tail first); false when they
// do not advance monotonically toward the snout along X.
bool graph_knots(const FrameMarkers& m, double heading, std::vector<double>& X,
                 std::vector<double>& Y) {
  const std::size_t n = m.s.size();
  const double c = std::cos(heading), sn = std::sin(heading);
  X.resize(n);
  Y.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = n - 1 - i;
    X[i] = c * m.x[j] + sn * m.y[j];
    Y[i] = -sn * m.x[j] + c * m.y[j];
  }
  for (std::size_t i = 1; i < n; ++i) {
    if (!(X[i] > X[i - 1])) return false;
  }
  return true;
}

// κ at body positions `at` from the graph Y(X) in the heading frame; false when the markers do not
// advance monotonically toward the tail along X (the caller falls back to the parametric form).
bool graph_curvature(const FrameMarkers& m, double heading, const std::vector<double>& at,
                     std::vector<double>& kappa) {
  const std::size_t n = m.s.size();
  std::vector<double> X, Y;
  if (!graph_knots(m, heading, X, Y)) return false;
  const NotAKnotSpline spline(X, Y);
  for (std::size_t p = 0; p < at.size(); ++p) {
    const double s = at[p];
    kappa[p] = kNan;
    if (!(s >= m.s.front() - 1e-12 && s <= m.s.back() + 1e-12)) continue;
    // Markers i (snout-ward) and i+1 around s, and their knots X[k + 1] > X[k].
    std::size_t i = 0;
    while (i + 2 < n && s > m.s[i + 1]) ++i;
    const std::size_t k = n - 2 - i;
    const double fraction = std::clamp((s - m.s[i]) / (m.s[i + 1] - m.s[i]), 0.0, 1.0);
    const double x = point_at_arc_fraction(spline, X[k], X[k + 1], fraction);
    double y, d1, d2;
    spline.evaluate(x, &y, &d1, &d2);
    kappa[p] = d2 / std::pow(1.0 + d1 * d1, 1.5);
  }
  return true;
}

// κ at body positions from x(s), y(s), each a not-a-knot spline over the anchored positions.
void parametric_curvature(const FrameMarkers& m, const std::vector<double>& at,
                          std::vector<double>& kappa) {
  const NotAKnotSpline sx(m.s, m.x), sy(m.s, m.y);
  for (std::size_t p = 0; p < at.size(); ++p) {
    kappa[p] = kNan;
    if (!(at[p] >= m.s.front() - 1e-12 && at[p] <= m.s.back() + 1e-12)) continue;
    double x, x1, x2, y, y1, y2;
    sx.evaluate(at[p], &x, &x1, &x2);
    sy.evaluate(at[p], &y, &y1, &y2);
    // s grows toward the tail: walking headward reverses the tangent, hence the sign.
    kappa[p] = (y1 * x2 - x1 * y2) / std::pow(x1 * x1 + y1 * y1, 1.5);
  }
}

// κ from the headward direction of each marker-to-marker chord: Φ(s) = ∫ θ ds is known at the
// markers (Φ_{i+1} − Φ_i = (s_{i+1} − s_i) · the chord's angle, which is the mean tangent angle
// over the chord to second order), interpolated by a not-a-knot spline; κ = −Φ''(s) (θ the
// headward tangent angle, s growing tailward). Exact in the limit for a uniform arc-length wave,
// whose θ(s) is a sinusoid.
NotAKnotSpline tangent_angle_integral(const FrameMarkers& m) {
  const std::size_t n = m.s.size();
  std::vector<double> phi(n, 0.0);
  double previous = 0.0;
  for (std::size_t j = 0; j + 1 < n; ++j) {
    double a = std::atan2(m.y[j] - m.y[j + 1], m.x[j] - m.x[j + 1]);
    if (j > 0) a = previous + std::remainder(a - previous, core::kTwoPi);  // unwrapped
    previous = a;
    phi[j + 1] = phi[j] + (m.s[j + 1] - m.s[j]) * a;
  }
  return NotAKnotSpline(m.s, phi);
}

void angle_curvature(const FrameMarkers& m, const std::vector<double>& at,
                     std::vector<double>& kappa) {
  const NotAKnotSpline integral = tangent_angle_integral(m);
  for (std::size_t p = 0; p < at.size(); ++p) {
    kappa[p] = kNan;
    if (!(at[p] >= m.s.front() - 1e-12 && at[p] <= m.s.back() + 1e-12)) continue;
    double v, d1, d2;
    integral.evaluate(at[p], &v, &d1, &d2);
    kappa[p] = -d2;
  }
}

}  // namespace

NotAKnotSpline::NotAKnotSpline(std::vector<double> x, std::vector<double> y)
    : x_(std::move(x)), y_(std::move(y)), m_(x_.size(), 0.0) {
  const std::size_t n = x_.size();
  if (n < 3) return;  // a line (or a point): no second derivative
  if (n == 3) {
    // Both not-a-knot conditions make the spline the parabola through the three points.
    const double d0 = (y_[1] - y_[0]) / (x_[1] - x_[0]), d1 = (y_[2] - y_[1]) / (x_[2] - x_[1]);
    std::fill(m_.begin(), m_.end(), 2.0 * (d1 - d0) / (x_[2] - x_[0]));
    return;
  }
  // Second derivatives M: continuity of the first derivative at interior knots (de Boor,
  // A Practical Guide to Splines, ch. IV), and a continuous third derivative at the second and
  // the second-to-last knot (not-a-knot).
  const auto N = Eigen::Index(n);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(N, N);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(N);
  auto h = [&](std::size_t i) { return x_[i + 1] - x_[i]; };
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const auto r = Eigen::Index(i);
    a(r, r - 1) = h(i - 1);
    a(r, r) = 2.0 * (h(i - 1) + h(i));
    a(r, r + 1) = h(i);
    b(r) = 6.0 * ((y_[i + 1] - y_[i]) / h(i) - (y_[i] - y_[i - 1]) / h(i - 1));
  }
  a(0, 0) = h(1);
  a(0, 1) = -(h(0) + h(1));
  a(0, 2) = h(0);
  a(N - 1, N - 3) = h(n - 2);
  a(N - 1, N - 2) = -(h(n - 3) + h(n - 2));
  a(N - 1, N - 1) = h(n - 3);
  const Eigen::VectorXd m = a.partialPivLu().solve(b);
  for (std::size_t i = 0; i < n; ++i) m_[i] = m(Eigen::Index(i));
}

std::size_t NotAKnotSpline::interval(double x) const {
  if (x_.size() < 2) return 0;
  const auto upper = std::upper_bound(x_.begin(), x_.end(), x);
  return std::size_t(
      std::clamp<std::ptrdiff_t>(upper - x_.begin() - 1, 0, std::ptrdiff_t(x_.size()) - 2));
}

void NotAKnotSpline::evaluate(double x, double* value, double* d1, double* d2) const {
  if (x_.size() < 2) {
    *value = y_.empty() ? kNan : y_.front();
    *d1 = *d2 = 0.0;
    return;
  }
  const std::size_t i = interval(x);
  const double h = x_[i + 1] - x_[i];
  const double a = (x_[i + 1] - x) / h, b = (x - x_[i]) / h;
  const double m0 = m_[i], m1 = m_[i + 1];
  *value = a * y_[i] + b * y_[i + 1] + h * h / 6.0 * ((a * a * a - a) * m0 + (b * b * b - b) * m1);
  *d1 = (y_[i + 1] - y_[i]) / h + h / 6.0 * (-(3.0 * a * a - 1.0) * m0 + (3.0 * b * b - 1.0) * m1);
  *d2 = a * m0 + b * m1;
}

namespace {

// The midline estimators' own checks besides validate(): they interpolate (no smoothing) and
// "natural" is spline_curvature's.
void check_options(const core::MarkerTracks& tracks, const CurvatureOptions& options) {
  validate(options, tracks.markers());
  if (options.representation == "natural") {
    throw core::InputError("", "representation", options.representation,
                           "auto, graph or angle (natural: spline_curvature)");
  }
}

// Body positions of the markers: known, or the mean chord length from marker 0 over the frames
// where consecutive markers are both present (NaN past a marker never seen with its neighbour).
std::vector<double> marker_body_positions(const core::MarkerTracks& tracks,
                                          const CurvatureOptions& options) {
  if (!options.marker_positions_s_m.empty()) return options.marker_positions_s_m;
  std::vector<double> marker_s(std::size_t(tracks.markers()), kNan);
  double along = 0.0;
  for (int j = 0; j < tracks.markers(); ++j) {
    if (j > 0) {
      double sum = 0.0;
      int count = 0;
      for (int f = 0; f < tracks.frames(); ++f) {
        if (!tracks.present(f, j) || !tracks.present(f, j - 1)) continue;
        sum += std::hypot(tracks.x_m(f, j) - tracks.x_m(f, j - 1),
                          tracks.y_m(f, j) - tracks.y_m(f, j - 1));
        ++count;
      }
      if (count == 0) break;  // the rest of the body has no anchor
      along += sum / count;
    }
    marker_s[std::size_t(j)] = along;
  }
  return marker_s;
}

// Heading of the whole record when none is given: the circular mean of each frame's direction
// from its last marker to its first (a per-frame axis swings with the wave and, on a body holding
// about one wavelength, turned the fit's frame enough to shift the crest by 0.05 cycles). NaN when
// no frame has two markers.
double record_heading(const core::MarkerTracks& tracks, double heading_rad) {
  if (std::isfinite(heading_rad)) return heading_rad;
  double cx = 0.0, cy = 0.0;
  for (int f = 0; f < tracks.frames(); ++f) {
    int first = -1, last = -1;
    for (int j = 0; j < tracks.markers(); ++j) {
      if (!tracks.present(f, j)) continue;
      if (first < 0) first = j;
      last = j;
    }
    if (first < 0 || last == first) continue;
    const double dx = tracks.x_m(f, first) - tracks.x_m(f, last);
    const double dy = tracks.y_m(f, first) - tracks.y_m(f, last);
    const double norm = std::hypot(dx, dy);
    if (norm > 0.0) {
      cx += dx / norm;
      cy += dy / norm;
    }
  }
  return (cx != 0.0 || cy != 0.0) ? std::atan2(cy, cx) : kNan;
}

FrameMarkers frame_markers(const core::MarkerTracks& tracks, int f,
                           const std::vector<double>& marker_s) {
  FrameMarkers m;
  for (int j = 0; j < tracks.markers(); ++j) {
    if (!tracks.present(f, j) || !std::isfinite(marker_s[std::size_t(j)])) continue;
    m.s.push_back(marker_s[std::size_t(j)]);
    m.x.push_back(tracks.x_m(f, j));
    m.y.push_back(tracks.y_m(f, j));
  }
  return m;
}

FrameMarkers without(const FrameMarkers& m, std::size_t i) {
  FrameMarkers r = m;
  r.s.erase(r.s.begin() + std::ptrdiff_t(i));
  r.x.erase(r.x.begin() + std::ptrdiff_t(i));
  r.y.erase(r.y.begin() + std::ptrdiff_t(i));
  return r;
}

// Where the graph form puts a body position s between the reduced set's markers i and i + 1
// (lab frame); the parametric x(s), y(s) where the graph does not exist.
Eigen::Vector2d graph_prediction(const FrameMarkers& m, double heading, std::size_t i, double s) {
  std::vector<double> X, Y;
  if (!graph_knots(m, heading, X, Y)) {
    const NotAKnotSpline sx(m.s, m.x), sy(m.s, m.y);
    double x, x1, x2, y, y1, y2;
    sx.evaluate(s, &x, &x1, &x2);
    sy.evaluate(s, &y, &y1, &y2);
    return {x, y};
  }
  const NotAKnotSpline spline(X, Y);
  const std::size_t k = m.s.size() - 2 - i;
  const double fraction = (s - m.s[i]) / (m.s[i + 1] - m.s[i]);
  const double x = point_at_arc_fraction(spline, X[k], X[k + 1], fraction);
  double y, d1, d2;
  spline.evaluate(x, &y, &d1, &d2);
  const double c = std::cos(heading), sn = std::sin(heading);
  return {c * x - sn * y, sn * x + c * y};
}

// Where the angle form puts s between markers i and i + 1: the tailward unit tangent
// −(cos θ, sin θ), θ = Φ'(u), integrated from marker i forward and from marker i + 1 back
// (Gauss–Legendre), averaged.
Eigen::Vector2d angle_prediction(const FrameMarkers& m, std::size_t i, double s) {
  const NotAKnotSpline integral = tangent_angle_integral(m);
  auto walk = [&](double from, double to) {
    const double mid = 0.5 * (from + to), half = 0.5 * (to - from);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (std::size_t k = 0; k < kGaussNodes.size(); ++k) {
      double v, theta, d2;
      integral.evaluate(mid + half * kGaussNodes[k], &v, &theta, &d2);
      sum -= kGaussWeights[k] * Eigen::Vector2d(std::cos(theta), std::sin(theta));
    }
    return Eigen::Vector2d(half * sum);
  };
  const Eigen::Vector2d from_head = Eigen::Vector2d(m.x[i], m.y[i]) + walk(m.s[i], s);
  const Eigen::Vector2d from_tail = Eigen::Vector2d(m.x[i + 1], m.y[i + 1]) + walk(m.s[i + 1], s);
  return 0.5 * (from_head + from_tail);
}

}  // namespace

RepresentationChoice choose_representation(const core::MarkerTracks& tracks,
                                           const CurvatureOptions& options) {
  validate(options, tracks.markers());
  const std::vector<double> marker_s = marker_body_positions(tracks, options);
  const double heading = record_heading(tracks, options.heading_rad);
  RepresentationChoice choice;
  // Frames spread over the record: enough to average the tracking noise, few enough that the
  // choice costs a fraction of the curvature itself.
  constexpr int kMaxFrames = 100;
  const int stride = std::max(1, tracks.frames() / kMaxFrames);
  double graph_sum = 0.0, angle_sum = 0.0;
  for (int f = 0; f < tracks.frames(); f += stride) {
    const FrameMarkers m = frame_markers(tracks, f, marker_s);
    // One more marker than a curvature needs, so every reduced set is still a valid one.
    if (int(m.s.size()) < std::max(options.min_markers, 4) + 1) continue;
    const double frame_heading_rad = frame_heading(m, heading);
    for (std::size_t left_out = 1; left_out + 1 < m.s.size(); ++left_out) {
      const FrameMarkers reduced = without(m, left_out);
      const Eigen::Vector2d truth(m.x[left_out], m.y[left_out]);
      const double s = m.s[left_out];
      graph_sum +=
          (graph_prediction(reduced, frame_heading_rad, left_out - 1, s) - truth).squaredNorm();
      angle_sum += (angle_prediction(reduced, left_out - 1, s) - truth).squaredNorm();
      ++choice.predictions;
    }
  }
  if (choice.predictions == 0) return choice;  // nothing to compare: the default stays
  choice.graph_rms_m = std::sqrt(graph_sum / choice.predictions);
  choice.angle_rms_m = std::sqrt(angle_sum / choice.predictions);
  if (choice.angle_rms_m < choice.graph_rms_m) choice.representation = "angle";
  return choice;
}

core::Field midline_curvature(const core::MarkerTracks& tracks, const CurvatureOptions& options) {
  check_options(tracks, options);
  const bool angle = options.representation == "angle" ||
                     (options.representation == "auto" &&
                      choose_representation(tracks, options).representation == "angle");
  const std::vector<double> marker_s = marker_body_positions(tracks, options);
  core::Field field{"curvature", "1/m", core::kCurvatureSign, {}, {}, {}};
  field.positions_s_m = options.positions_s_m;
  if (field.positions_s_m.empty()) field.positions_s_m = marker_s;
  const auto positions = field.positions_s_m.size();
  field.times_s.resize(std::size_t(tracks.frames()));
  field.values = core::RowMatrix::Constant(tracks.frames(), Eigen::Index(positions), kNan);
  std::vector<double> kappa(positions);
  const double heading = record_heading(tracks, options.heading_rad);
  for (int f = 0; f < tracks.frames(); ++f) {
    field.times_s[std::size_t(f)] = tracks.time_s(f);
    const FrameMarkers m = frame_markers(tracks, f, marker_s);
    if (int(m.s.size()) < options.min_markers) continue;
    if (angle) {
      angle_curvature(m, field.positions_s_m, kappa);
    } else if (!graph_curvature(m, frame_heading(m, heading), field.positions_s_m, kappa)) {
      parametric_curvature(m, field.positions_s_m, kappa);
    }
    for (std::size_t p = 0; p < positions; ++p) field.values(f, Eigen::Index(p)) = kappa[p];
  }
  return field;
}

}  // namespace scincus::tracking
