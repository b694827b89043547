#pragma once
// Constructed midlines for the convexity-timing tests, written here independently of
// core::BodyWave and of the library's curvature estimator: each family gives its marker positions
// by numerical quadrature of its own definition, and its curvature κ(s,t) in closed form (or from
// the closed-form graph curvature at the material point), with docs/DESIGN.md §3 sign (κ > 0 where
// the body is concave on the animal's left; walking tailward-to-snout, a left turn is positive).
//
//   serpenoid     a uniform arc-length travelling wave: the snout-ward tangent angle
//                 θ(s,t) = θ0 sin(2π(s/Λ − f t)), so κ = −∂θ/∂s exactly; the head moves forward.
//   fixed_head    a sine in lab x, y = A sin(k x + ω t) for x ≤ 0, with the head end held at x = 0:
//                 a body point slides along the curve as the wave passes, so its curvature crest
//                 is asymmetric in time.
//   growing       y = A(x′) sin(k x′ + ω t) with the amplitude growing linearly toward the tail and
//                 the head moving forward (x′ = x − v t).
// Every family is then rotated by a heading ψ and shifted, so the lab axes are not the body's.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/marker_tracks.hpp"
#include "core/side.hpp"

namespace scincus::neuromech::testing {

enum class Family { serpenoid, fixed_head, growing };

inline const char* family_name(Family f) {
  switch (f) {
    case Family::serpenoid:
      return "serpenoid";
    case Family::fixed_head:
      return "fixed_head";
    case Family::growing:
      return "growing";
  }
  return "?";
}

struct Midline {
  Family family = Family::serpenoid;
  double length_m = 0.16;
  double f_hz = 2.5;
  double a_over_lambda = 0.2;       // serpenoid: of the resulting curve; growing: at the head
  double tail_a_over_lambda = 0.3;  // growing: at x′ = −L
  double waves_on_body = 1.0;       // ξ: arc length of the body over that of one wavelength
  double heading_rad = 0.4;
  double forward_speed_m_s = 0.1;  // serpenoid, growing: the head's speed along the heading
  // Derived.
  double theta0 = 0.0;    // serpenoid tangent-angle amplitude
  double lambda_m = 0.0;  // wavelength along x (graph families) or arc wavelength Λ (serpenoid)
  double amplitude_m = 0.0;

  static constexpr double kPi = std::numbers::pi;

  double period() const { return 1.0 / f_hz; }

  // Fix θ0 / λ / A from the shape parameters.
  void prepare() {
    if (family == Family::serpenoid) {
      // A/λ of the serpenoid from θ0 by quadrature over one arc wavelength: λ = Λ⟨cos θ⟩,
      // A = ½ (max y − min y); bisection on θ0 (A/λ grows monotonically with θ0 below ≈ 2 rad).
      lambda_m = length_m / waves_on_body;
      double lo = 0.0, hi = 2.0;
      for (int it = 0; it < 60; ++it) {
        theta0 = 0.5 * (lo + hi);
        (serpenoid_a_over_lambda() < a_over_lambda ? lo : hi) = theta0;
      }
    } else {
      // λ such that the body holds `waves_on_body` wavelengths of arc at the head's amplitude.
      double arc = 0.0;
      const int n = 2000;
      const double ak = 2.0 * kPi * a_over_lambda;
      for (int i = 0; i < n; ++i) {
        const double c = std::cos(2.0 * kPi * (i + 0.5) / n);
        arc += std::sqrt(1.0 + ak * ak * c * c) / n;
      }
      lambda_m = length_m / (waves_on_body * arc);
      amplitude_m = a_over_lambda * lambda_m;
    }
  }

  double serpenoid_a_over_lambda() const {
    const int n = 4000;
    double x = 0.0, y = 0.0, ymin = 0.0, ymax = 0.0;
    const double ds = lambda_m / n;
    for (int i = 0; i < n; ++i) {
      const double th = theta0 * std::sin(2.0 * kPi * (i + 0.5) / n);
      x += std::cos(th) * ds;
      y += std::sin(th) * ds;
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
    }
    return 0.5 * (ymax - ymin) / x;
  }

  // Graph families in the head frame (x′ ≤ 0 toward the tail): y, y′, y″.
  double amplitude_at(double xp) const {
    if (family == Family::fixed_head) return amplitude_m;
    const double head = a_over_lambda * lambda_m, tail = tail_a_over_lambda * lambda_m;
    return head + (tail - head) * (-xp / length_m);
  }
  void graph(double xp, double t, double* y, double* d1, double* d2) const {
    const double k = 2.0 * kPi / lambda_m, w = 2.0 * kPi * f_hz;
    const double a = amplitude_at(xp);
    const double da = family == Family::fixed_head
                          ? 0.0
                          : -(tail_a_over_lambda - a_over_lambda) * lambda_m / length_m;
    const double ph = k * xp + w * t, sn = std::sin(ph), cs = std::cos(ph);
    *y = a * sn;
    *d1 = da * sn + a * k * cs;
    *d2 = 2.0 * da * k * cs - a * k * k * sn;
  }
  // Arc length of the graph between x′ = a and b (a < b), composite 8-point Gauss–Legendre.
  double graph_arc(double a, double b, double t) const {
    static const double nodes[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                    -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                    0.7966664774136267,  0.9602898564975363};
    static const double weights[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                      0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                      0.2223810344533745, 0.1012285362903763};
    const int panels = std::max(1, int(std::ceil(32.0 * (b - a) / lambda_m)));
    const double h = (b - a) / panels;
    double sum = 0.0;
    for (int p = 0; p < panels; ++p) {
      const double mid = a + (p + 0.5) * h;
      for (int q = 0; q < 8; ++q) {
        double y, d1, d2;
        graph(mid + 0.5 * h * nodes[q], t, &y, &d1, &d2);
        sum += weights[q] * std::sqrt(1.0 + d1 * d1);
      }
    }
    return 0.5 * h * sum;
  }
  // x′ of the material point at arc length s from the head (Newton from x′ = x_start ≥ x′, whose
  // arc from the head is s_start).
  double graph_x_at(double s, double t, double x_start = 0.0, double s_start = 0.0) const {
    double x = x_start - (s - s_start);
    for (int it = 0; it < 50; ++it) {
      double y, d1, d2;
      graph(x, t, &y, &d1, &d2);
      const double residual = s_start + graph_arc(x, x_start, t) - s;
      const double step = residual / std::sqrt(1.0 + d1 * d1);
      x += step;
      if (std::abs(step) < 1e-15) break;
    }
    return x;
  }

  // The exact curvature at body position s (m from the snout), time t.
  double curvature(double s, double t) const {
    if (family == Family::serpenoid) {
      return -theta0 * 2.0 * kPi / lambda_m * std::cos(2.0 * kPi * (s / lambda_m - f_hz * t));
    }
    double y, d1, d2;
    graph(graph_x_at(s, t), t, &y, &d1, &d2);
    return d2 / std::pow(1.0 + d1 * d1, 1.5);  // walking toward +x′ (the snout): left turn > 0
  }

  // Body-frame positions of the material points `s` (ascending, m) at time t: snout at the origin
  // (plus the forward motion), tail toward −x.
  void body_points(const std::vector<double>& s, double t, std::vector<double>& x,
                   std::vector<double>& y) const {
    x.assign(s.size(), 0.0);
    y.assign(s.size(), 0.0);
    if (family == Family::serpenoid) {
      // r(s) = r_head − ∫₀ˢ (cos θ, sin θ) ds′ (θ is the snout-ward tangent), quadrature per gap.
      double px = 0.0, py = 0.0, ps = 0.0;
      for (std::size_t i = 0; i < s.size(); ++i) {
        const int n = std::max(1, int(std::ceil(400.0 * (s[i] - ps) / lambda_m)));
        const double h = (s[i] - ps) / n;
        for (int k = 0; k < n; ++k) {
          // Simpson on each sub-step.
          auto th = [&](double u) {
            return theta0 * std::sin(2.0 * kPi * (u / lambda_m - f_hz * t));
          };
          const double u0 = ps + k * h, um = u0 + 0.5 * h, u1 = u0 + h;
          px -= h / 6.0 * (std::cos(th(u0)) + 4.0 * std::cos(th(um)) + std::cos(th(u1)));
          py -= h / 6.0 * (std::sin(th(u0)) + 4.0 * std::sin(th(um)) + std::sin(th(u1)));
        }
        ps = s[i];
        x[i] = px;
        y[i] = py;
      }
    } else {
      double xs = 0.0, ss = 0.0;
      for (std::size_t i = 0; i < s.size(); ++i) {
        const double xp = graph_x_at(s[i], t, xs, ss);
        double yy, d1, d2;
        graph(xp, t, &yy, &d1, &d2);
        x[i] = xp;
        y[i] = yy;
        xs = xp;
        ss = s[i];
      }
    }
    const double v = family == Family::fixed_head ? 0.0 : forward_speed_m_s;
    for (auto& xi : x) xi += v * t;
  }

  // Marker tracks in the lab (rotated by the heading, shifted by (0.05, −0.02) m), with Gaussian
  // noise of `noise_m` on each coordinate.
  core::MarkerTracks tracks(const std::vector<double>& marker_s, double fps, double duration_s,
                            double noise_m = 0.0, unsigned seed = 1) const {
    core::MarkerTracks out;
    const int frames = int(std::lround(duration_s * fps));
    out.resize(frames, int(marker_s.size()));
    out.fps = fps;
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 1.0);
    const double c = std::cos(heading_rad), sn = std::sin(heading_rad);
    std::vector<double> x, y;
    for (int f = 0; f < frames; ++f) {
      body_points(marker_s, f / fps, x, y);
      for (std::size_t j = 0; j < marker_s.size(); ++j) {
        out.x_m(f, Eigen::Index(j)) = 0.05 + c * x[j] - sn * y[j] + noise_m * noise(rng);
        out.y_m(f, Eigen::Index(j)) = -0.02 + sn * x[j] + c * y[j] + noise_m * noise(rng);
        out.quality(f, Eigen::Index(j)) = 1.0f;
      }
    }
    return out;
  }

  // Exact maximal-convexity time of `side` at s near t_guess: the largest of convex·κ on a scan of
  // ± 0.06 T, then golden-section search.
  double exact_max_convex(double s, core::Side side, double t_guess) const {
    const double convex = -core::concave_sign(side);
    auto g = [&](double t) { return convex * curvature(s, t); };
    const double T = period();
    double best = t_guess, best_value = -1e300;
    for (int k = -30; k <= 30; ++k) {
      const double t = t_guess + 0.06 * T * k / 30.0;
      const double value = g(t);
      if (value > best_value) {
        best_value = value;
        best = t;
      }
    }
    double a = best - 0.002 * T, b = best + 0.002 * T;
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    double c = b - r * (b - a), d = a + r * (b - a), gc = g(c), gd = g(d);
    for (int it = 0; it < 60; ++it) {
      if (gc > gd) {
        b = d;
        d = c;
        gd = gc;
        c = b - r * (b - a);
        gc = g(c);
      } else {
        a = c;
        c = d;
        gc = gd;
        d = a + r * (b - a);
        gd = g(d);
      }
    }
    return 0.5 * (a + b);
  }
};

// Markers spread evenly from the snout to `tail_fraction` of the body.
inline std::vector<double> marker_positions(const Midline& m, int markers,
                                            double tail_fraction = 1.0) {
  std::vector<double> s;
  for (int i = 0; i < markers; ++i) s.push_back(m.length_m * tail_fraction * i / (markers - 1));
  return s;
}

// The exact maximal-convexity times of `side` at s inside [t0, t1], from a scan of the closed-form
// curvature every T/100 and golden-section refinement (the test's own finder).
inline std::vector<double> exact_crests(const Midline& m, double s, core::Side side, double t0,
                                        double t1) {
  const double convex = -core::concave_sign(side), dt = m.period() / 100.0;
  std::vector<double> crests;
  double before = convex * m.curvature(s, t0), here = convex * m.curvature(s, t0 + dt);
  for (double t = t0 + dt; t + dt <= t1; t += dt) {
    const double after = convex * m.curvature(s, t + dt);
    if (here > 0.0 && here >= before && here > after) {
      crests.push_back(m.exact_max_convex(s, side, t));
    }
    before = here;
    here = after;
  }
  return crests;
}

// Reference v_EMG / v_curvature from exact events: ordinary least squares of the mean crest delay
// (and of delay + lag·T) on position, each electrode's crests paired with the first crest at or
// after each crest of the first electrode (the wave travels tailward, delays < T). Per electrode:
// its position s_m, its crests, its placed lag (cycles) and shift_s, the time subtracted from its
// crests to put them on the first electrode's clock (half a cycle for the other side).
struct ElectrodeEvents {
  double s_m = 0.0;
  std::vector<double> crests;
  double lag_cycles = 0.0;
  double shift_s = 0.0;
};

inline double true_speed_ratio(const std::vector<ElectrodeEvents>& electrodes, double period_s) {
  std::vector<double> s, delay, onset;
  for (const auto& e : electrodes) {
    double sum = 0.0;
    int n = 0;
    for (double t0 : electrodes.front().crests) {
      for (double t : e.crests) {
        if (t - e.shift_s >= t0 - 1e-9) {
          sum += t - e.shift_s - t0;
          ++n;
          break;
        }
      }
    }
    s.push_back(e.s_m);
    delay.push_back(sum / n);
    onset.push_back(sum / n + e.lag_cycles * period_s);
  }
  auto slope = [&](const std::vector<double>& y) {
    double ms = 0, my = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      ms += s[i] / double(s.size());
      my += y[i] / double(s.size());
    }
    double sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      sxx += (s[i] - ms) * (s[i] - ms);
      sxy += (s[i] - ms) * (y[i] - my);
    }
    return sxy / sxx;
  };
  return slope(delay) / slope(onset);  // v_EMG / v_curvature = slope_curvature / slope_EMG
}

}  // namespace scincus::neuromech::testing
