#include "rft_model/sampling.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/body_wave.hpp"
#include "core/units.hpp"

namespace scincus::rft {
namespace {

// Gauss–Legendre nodes and weights on [−1, 1] (Newton on P_n; Golub–Welsch is not needed for
// the few points per element used here).
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(n, 0.0);
  w.assign(n, 0.0);
  if (n == 1) {
    w[0] = 2.0;
    return;
  }
  for (int i = 0; i < n; ++i) {
    double z = std::cos(core::kPi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1.0);
      const double step = p1 / dp;
      z -= step;
      if (std::abs(step) < 1e-16) break;
    }
    x[i] = -z;
    w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
}

std::vector<double> breakpoints(const Body& body, const SamplingOptions& o) {
  std::vector<double> b;
  for (int e = 0; e <= o.elements; ++e) b.push_back(body.length_m * e / o.elements);
  // Requested positions become element boundaries, so their torque is an exact cut of the rule.
  for (double s : o.boundaries_s) {
    if (s > 0.0 && s < body.length_m) b.push_back(s);
  }
  std::sort(b.begin(), b.end());
  std::vector<double> unique;
  for (double s : b) {
    if (unique.empty() || s - unique.back() > 1e-9 * body.length_m) unique.push_back(s);
  }
  return unique;
}

// The curve coordinate x(σ) — the inverse of BodyWave's arc-length map — and along it sin kx and
// the headward tangent (cos θ, sin θ), tan θ = Ak cos kx, tabulated once per solve and interpolated
// by cubic Hermite with their exact σ-derivatives (dx/dσ = cos θ, d(sin kx)/dσ = k cos kx cos θ,
// dθ/dσ = κ = −A k² sin kx cos³θ), so sampling a node needs no trigonometry, no square root and
// no Newton iteration. Only a quarter wave is stored: with Λ the arc length of one wavelength,
// x(σ) − (λ/Λ)σ has period Λ/2 and is odd, because the arc-length integrand √(1 + (Ak cos kx)²)
// has period λ/2 and is even; over σ → σ + Λ/2, sin kx and sin θ change sign, and both cos θ and
// sin θ are even in σ. With 256 intervals per quarter wave (512 above A/λ = 0.5, where the
// curvature peaks sharply) the interpolation error (O(h⁴)) is below about 1e-7 of L, v_w and 1 rad
// for A/λ ≤ 1 (tests/rft_model/self_propulsion_test.cpp compares the sampled body with
// BodyWave), far below the quadrature error at any practical node count.
class ArcTable {
 public:
  explicit ArcTable(const core::BodyWave& bw)
      : ArcTable(bw, bw.a_over_lambda() > 0.5 ? 512 : 256) {}
  ArcTable(const core::BodyWave& bw, int intervals)
      : lambda_(bw.lambda_m()),
        period_(bw.arc_per_wavelength() * bw.lambda_m()),
        ratio_(1.0 / bw.arc_per_wavelength()),
        slope_(core::kTwoPi * bw.a_over_lambda()),
        k_(core::kTwoPi / bw.lambda_m()),
        h_(0.25 * period_ / intervals),
        inv_h_(1.0 / h_),
        inv_half_(2.0 / period_) {
    const std::size_t n = std::size_t(intervals) + 1;
    knots_.resize(n);
    // Newton on σ(x) = σ_i from the previous node's tangent prediction: its error is O(h²), so
    // one or two steps reach rounding (BodyWave::x_at_arc_length would restart from σ/Λ·λ).
    double x = 0.0, dx = 1.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double sigma = h_ * double(i);
      if (i > 0) x += h_ * dx;
      for (int iteration = 0; iteration < 50; ++iteration) {
        const double step = (bw.arc_length_at(x) - sigma) * dx_dsigma(x);
        x -= step;
        // Quadratic convergence: after a step below 1e-9 λ the error is below rounding.
        if (std::abs(step) <= 1e-9 * lambda_) break;
      }
      dx = dx_dsigma(x);
      const double sine = std::sin(k_ * x), cosine = std::cos(k_ * x);
      const double ct = dx, st = slope_ * cosine * dx;  // cos θ, sin θ
      const double kappa = -slope_ * k_ * sine * ct * ct * ct;
      // Derivatives are stored times h, as the Hermite basis uses them.
      knots_[i] = {x - ratio_ * sigma,
                   h_ * (dx - ratio_),
                   sine,
                   h_ * k_ * cosine * ct,
                   ct,
                   -h_ * st * kappa,
                   st,
                   h_ * ct * kappa};
    }
  }

  // x(σ), sin kx(σ) and the headward tangent (cos θ, sin θ) there.
  void eval(double sigma, double& x, double& sine, double& cos_theta, double& sin_theta) const {
    const double turns = std::floor(sigma * inv_half_ + 0.5);  // σ = turns·Λ/2 + r, |r| ≤ Λ/4
    double r = sigma - turns * 0.5 * period_;
    const double sign = r < 0.0 ? -1.0 : 1.0;
    r = std::abs(r);
    const double u = r * inv_h_;
    const std::size_t i = std::min(std::size_t(u), knots_.size() - 2);
    const double t = u - double(i);
    const double t2 = t * t, t3 = t2 * t;
    const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2,
                 h11 = t3 - t2;
    const Knot &a = knots_[i], &b = knots_[i + 1];
    const double flip = (std::int64_t(turns) & 1) != 0 ? -1.0 : 1.0;
    x = turns * 0.5 * lambda_ +
        sign * (ratio_ * r + h00 * a.q + h10 * a.dq + h01 * b.q + h11 * b.dq);
    sine = flip * sign * (h00 * a.s + h10 * a.ds + h01 * b.s + h11 * b.ds);
    cos_theta = h00 * a.ct + h10 * a.dct + h01 * b.ct + h11 * b.dct;
    sin_theta = flip * (h00 * a.st + h10 * a.dst + h01 * b.st + h11 * b.dst);
  }

 private:
  double dx_dsigma(double x) const {
    const double c = slope_ * std::cos(k_ * x);
    return 1.0 / std::sqrt(1.0 + c * c);
  }
  struct Knot {
    double q, dq, s, ds, ct, dct, st, dst;  // x − (λ/Λ)σ, sin kx, cos θ, sin θ; derivatives × h
  };
  double lambda_, period_, ratio_, slope_, k_, h_, inv_h_, inv_half_;
  std::vector<Knot> knots_;
};

// BodyWave's kinematics (body frame) of the material point s at t, from the curve point x it
// occupies: r = (x − v_w t, A sin kx), headward tangent at tan θ = Ak cos kx,
// v = (c_s cos θ − v_w, c_s sin θ).
struct PointMaker {
  const ArcTable& table;
  double amplitude, v_w, c_s, mirror;

  BodyPoint operator()(double s, double t) const {
    double x, sine, c, sn;
    table.eval(c_s * t - s, x, sine, c, sn);
    return {x - v_w * t, mirror * amplitude * sine, c_s * c - v_w, mirror * c_s * sn, c,
            mirror * sn};
  }
};

}  // namespace

Sampling sample_wave(const Body& body, const WaveSpec& wave, const SamplingOptions& o) {
  const core::BodyWave bw(body.length_m, wave.a_over_lambda, wave.xi, wave.f_hz);
  const ArcTable table(bw);
  Sampling g;
  g.phases = o.phases;
  g.gauss_points = o.gauss_points;
  g.period_s = bw.period_s();
  g.lambda_m = bw.lambda_m();
  g.wave_speed_m_s = bw.wave_speed_m_s();
  g.arc_speed_m_s = bw.arc_per_wavelength() * bw.wave_speed_m_s();
  // κ = −A k² sin(phase)/(…): the left side is most convex (κ most negative) at phase π/2, i.e.
  // at curve x = λ/4; the mirrored wave flips κ, so there it is phase 3π/2.
  g.sigma_max_convex_left = bw.arc_length_at((wave.mirror ? 0.75 : 0.25) * bw.lambda_m());
  g.boundary_s = breakpoints(body, o);
  g.boundaries = int(g.boundary_s.size());
  std::vector<double> gx, gw;
  gauss_legendre(o.gauss_points, gx, gw);
  for (int e = 0; e + 1 < g.boundaries; ++e) {
    const double a = g.boundary_s[e], b = g.boundary_s[e + 1];
    for (int q = 0; q < o.gauss_points; ++q) {
      const double s = 0.5 * (a + b) + 0.5 * (b - a) * gx[q];
      g.node_s.push_back(s);
      g.area.push_back(0.5 * (b - a) * gw[q] * body.width_at(s));
    }
  }
  g.nodes = int(g.node_s.size());
  for (double a : g.area) g.total_area_m2 += a;
  const PointMaker make{table, bw.amplitude_m(), g.wave_speed_m_s, g.arc_speed_m_s,
                        wave.mirror ? -1.0 : 1.0};
  const std::size_t total = std::size_t(g.phases) * std::size_t(g.nodes);
  for (auto* v : {&g.dx, &g.dy, &g.vx, &g.vy, &g.c, &g.sn}) v->resize(total);
  g.bound.reserve(std::size_t(g.phases) * std::size_t(g.boundaries));
  std::vector<BodyPoint> points(std::size_t(g.nodes));
  for (int j = 0; j < g.phases; ++j) {
    const double t = g.period_s * j / g.phases;
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (int i = 0; i < g.nodes; ++i) {
      points[std::size_t(i)] = make(g.node_s[std::size_t(i)], t);
      centroid += g.area[std::size_t(i)] *
                  Eigen::Vector2d(points[std::size_t(i)].x, points[std::size_t(i)].y);
    }
    centroid /= g.total_area_m2;
    g.centroid.push_back(centroid);
    const std::size_t base = std::size_t(j) * std::size_t(g.nodes);
    for (int i = 0; i < g.nodes; ++i) {
      const BodyPoint& p = points[std::size_t(i)];
      g.dx[base + i] = p.x - centroid.x();
      g.dy[base + i] = p.y - centroid.y();
      g.vx[base + i] = p.vx;
      g.vy[base + i] = p.vy;
      g.c[base + i] = p.c;
      g.sn[base + i] = p.sn;
    }
    for (double s : g.boundary_s) {
      const BodyPoint b = make(s, t);
      g.bound.emplace_back(b.x - centroid.x(), b.y - centroid.y());
    }
    BodyPoint head = make(0.0, t);
    head.x -= centroid.x();
    head.y -= centroid.y();
    g.head.push_back(head);
  }
  return g;
}

BodySample sample_body(const Body& body, const WaveSpec& wave, double s_m, double t_s) {
  const core::BodyWave bw(body.length_m, wave.a_over_lambda, wave.xi, wave.f_hz);
  const ArcTable table(bw);
  const PointMaker make{table, bw.amplitude_m(), bw.wave_speed_m_s(),
                        bw.arc_per_wavelength() * bw.wave_speed_m_s(), wave.mirror ? -1.0 : 1.0};
  const BodyPoint p = make(s_m, t_s);
  return {p.x, p.y, p.vx, p.vy, std::atan2(p.sn, p.c)};
}

}  // namespace scincus::rft
