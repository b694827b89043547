#include "rft_model/self_propulsion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <ceres/jet.h>
#include <fmt/format.h>
#include <Eigen/Dense>

#include "core/body_wave.hpp"
#include "core/error.hpp"
#include "core/phase.hpp"
#include "core/units.hpp"
#include "rft_model/effects.hpp"
#include "rft_model/root_finding.hpp"

namespace scincus::rft {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One quadrature node at one phase: body-frame position and velocity, headward tangent
// (cos θ, sin θ), and weight × width (m²: the element's projected area).
struct Node {
  double x, y, vx, vy, c, sn, area;
};

// The body sampled at every node and phase, built once per solve.
struct Sampling {
  int phases = 0, nodes = 0, boundaries = 0;
  double period_s = 0.0, arc_speed_m_s = 0.0, lambda_m = 0.0, wave_speed_m_s = 0.0;
  double sigma_max_convex_left = 0.0;  // curve arc at which the left side is maximally convex
  std::vector<double> node_s, boundary_s;
  std::vector<Node> node;              // phases × nodes
  std::vector<Eigen::Vector2d> bound;  // phases × boundaries (positions)
  std::vector<Node> head;              // per phase: the snout (area = plate area)
  std::vector<Eigen::Vector2d> centroid;
  double total_area_m2 = 0.0;
};

// Gauss–Legendre nodes and weights on [−1, 1] (Newton on P_n; Golub–Welsch is not needed for
// the few points per element used here).
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(n, 0.0);
  w.assign(n, 0.0);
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
      if (n == 1) p1 = z, p0 = 1.0;
      dp = n * (z * p1 - p0) / (z * z - 1.0);
      const double step = p1 / dp;
      z -= step;
      if (std::abs(step) < 1e-16) break;
    }
    x[i] = -z;
    w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
  if (n == 1) {
    x[0] = 0.0;
    w[0] = 2.0;
  }
}

std::vector<double> breakpoints(const Body& body, const PropulsionOptions& o) {
  std::vector<double> b;
  for (int e = 0; e <= o.elements; ++e) b.push_back(body.length_m * e / o.elements);
  // Requested positions become element boundaries, so their torque is an exact cut of the rule.
  for (double p : o.positions_svl) {
    const double s = p * o.svl_over_length * body.length_m;
    if (s > 0.0 && s < body.length_m) b.push_back(s);
  }
  std::sort(b.begin(), b.end());
  std::vector<double> unique;
  for (double s : b) {
    if (unique.empty() || s - unique.back() > 1e-9 * body.length_m) unique.push_back(s);
  }
  return unique;
}

// x(σ), the inverse of BodyWave's arc-length map, tabulated once per solve from exact values of
// BodyWave::x_at_arc_length and interpolated by cubic Hermite (dx/dσ = cos θ is known exactly).
// Only a quarter wave is stored: q(σ) = x(σ) − (λ/Λ)σ has period Λ/2 and is odd (Λ: arc length of
// one wavelength), because the arc-length integrand √(1 + (Ak cos kx)²) has period λ/2 and is even.
// With 256 intervals per quarter wave the interpolation error (O(h⁴)) is below 1e-7 of L and v_w
// for A/λ ≤ 1, far below the quadrature error at any practical element and phase count
// (tests/rft_model/self_propulsion_test.cpp compares the sampled body with BodyWave).
class ArcInverse {
 public:
  explicit ArcInverse(const core::BodyWave& bw, int intervals = 256)
      : lambda_(bw.lambda_m()),
        period_(bw.arc_per_wavelength() * bw.lambda_m()),
        ratio_(1.0 / bw.arc_per_wavelength()),
        slope_(core::kTwoPi * bw.a_over_lambda()),
        k_(core::kTwoPi / bw.lambda_m()),
        h_(0.25 * period_ / intervals) {
    q_.resize(std::size_t(intervals) + 1);
    dq_.resize(q_.size());
    for (int i = 0; i <= intervals; ++i) {
      const double sigma = h_ * i;
      const double x = bw.x_at_arc_length(sigma);
      q_[i] = x - ratio_ * sigma;
      dq_[i] = dx_dsigma(x) - ratio_;
    }
  }
  double x(double sigma) const {
    const double half = 0.5 * period_;
    const double turns = std::floor(sigma / half + 0.5);  // σ = turns·Λ/2 + r, r in [−Λ/4, Λ/4)
    double r = sigma - turns * half;
    const double sign = r < 0.0 ? -1.0 : 1.0;
    r = std::abs(r);
    const double u = r / h_;
    std::size_t i = std::min(std::size_t(u), q_.size() - 2);
    const double t = u - double(i);
    const double t2 = t * t, t3 = t2 * t;
    const double q = (2 * t3 - 3 * t2 + 1) * q_[i] + (t3 - 2 * t2 + t) * h_ * dq_[i] +
                     (-2 * t3 + 3 * t2) * q_[i + 1] + (t3 - t2) * h_ * dq_[i + 1];
    return turns * 0.5 * lambda_ + ratio_ * r * sign + sign * q;
  }
  double k() const { return k_; }
  double slope() const { return slope_; }

 private:
  double dx_dsigma(double x) const {
    const double c = slope_ * std::cos(k_ * x);
    return 1.0 / std::sqrt(1.0 + c * c);
  }
  double lambda_, period_, ratio_, slope_, k_, h_;
  std::vector<double> q_, dq_;
};

Sampling sample(const Body& body, const WaveSpec& wave, const PropulsionOptions& o) {
  const core::BodyWave bw(body.length_m, wave.a_over_lambda, wave.xi, wave.f_hz);
  const ArcInverse inverse(bw);
  Sampling g;
  g.phases = o.phases;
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
  std::vector<double> node_area;
  for (int e = 0; e + 1 < g.boundaries; ++e) {
    const double a = g.boundary_s[e], b = g.boundary_s[e + 1];
    for (int q = 0; q < o.gauss_points; ++q) {
      const double s = 0.5 * (a + b) + 0.5 * (b - a) * gx[q];
      g.node_s.push_back(s);
      node_area.push_back(0.5 * (b - a) * gw[q] * body.width_at(s));
    }
  }
  g.nodes = int(g.node_s.size());
  for (double a : node_area) g.total_area_m2 += a;
  const double mirror = wave.mirror ? -1.0 : 1.0;
  const double amplitude = bw.amplitude_m(), v_w = g.wave_speed_m_s, c_s = g.arc_speed_m_s;
  // BodyWave's kinematics (body frame) from the curve coordinate x of the material point s at t:
  // r = (x − v_w t, A sin kx), headward tangent at tan θ = Ak cos kx, v = (c_s cos θ − v_w, c_s sin
  // θ).
  auto make = [&](double s, double t, double area) {
    const double x = inverse.x(c_s * t - s);
    const double phase = inverse.k() * x;
    const double slope = inverse.slope() * std::cos(phase);
    const double c = 1.0 / std::sqrt(1.0 + slope * slope), sn = slope * c;
    return Node{x - v_w * t,
                mirror * amplitude * std::sin(phase),
                c_s * c - v_w,
                mirror * c_s * sn,
                c,
                mirror * sn,
                area};
  };
  g.node.reserve(std::size_t(g.phases) * g.nodes);
  for (int j = 0; j < g.phases; ++j) {
    const double t = g.period_s * j / g.phases;
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (int i = 0; i < g.nodes; ++i) {
      g.node.push_back(make(g.node_s[i], t, node_area[i]));
      centroid += node_area[i] * Eigen::Vector2d(g.node.back().x, g.node.back().y);
    }
    g.centroid.push_back(centroid / g.total_area_m2);
    for (double s : g.boundary_s) {
      const Node b = make(s, t, 0.0);
      g.bound.emplace_back(b.x, b.y);
    }
    g.head.push_back(make(0.0, t, body.width_m * body.width_m));
  }
  return g;
}

template <class T>
struct Wrench {
  T fx{}, fy{}, m{};  // net force and torque about the phase's centroid
};

// The solve's inner loop with the force law fixed at compile time (the kernel variant is chosen
// once per call by phase_wrench's switch, not tested per node).
template <ForceLaw kLaw, class T>
Wrench<T> fast_wrench(const Sampling& g, const LawCoefficients<T>& c,
                      const std::optional<HeadDrag>& head, int j, const T& vx, const T& vy,
                      const T& w) {
  Wrench<T> total;
  const double rx = g.centroid[j].x(), ry = g.centroid[j].y();
  const Node* n = &g.node[std::size_t(j) * g.nodes];
  auto add = [&](const T& fx, const T& fy, double dx, double dy) {
    total.fx += fx;
    total.fy += fy;
    total.m += dx * fy - dy * fx;
  };
  for (int i = 0; i < g.nodes; ++i) {
    const Node& node = n[i];
    const double dx = node.x - rx, dy = node.y - ry;
    const T ux = node.vx + vx - w * dy;
    const T uy = node.vy + vy + w * dx;
    const T u_t = ux * node.c + uy * node.sn;
    const T u_n = uy * node.c - ux * node.sn;
    const Eigen::Matrix<T, 2, 1> f = element_force(kLaw, c, u_t, u_n);
    add(node.area * (f(0) * node.c - f(1) * node.sn), node.area * (f(0) * node.sn + f(1) * node.c),
        dx, dy);
  }
  if (head) {
    const Node& node = g.head[j];
    const double dx = node.x - rx, dy = node.y - ry;
    const T ux = node.vx + vx - w * dy;
    const T uy = node.vy + vy + w * dx;
    const Eigen::Matrix<T, 2, 1> f = head->force(kLaw, c, T(ux * node.c + uy * node.sn),
                                                 T(uy * node.c - ux * node.sn), node.c, node.sn);
    add(f(0), f(1), dx, dy);
  }
  return total;
}

// The solve's kernel: forces on every node of one phase for a rigid motion (surge vx, sway vy,
// yaw rate w about the centroid) added to the body-frame wave velocity. Optionally stores the
// per-node forces (N) and returns the power delivered to the medium.
template <class T>
Wrench<T> phase_wrench(const Sampling& g, const Medium& medium, const LawCoefficients<T>& c,
                       const std::optional<HeadDrag>& head, int j, const T& vx, const T& vy,
                       const T& w, std::vector<Eigen::Vector2d>* forces = nullptr,
                       double* power = nullptr, Eigen::Vector2d* head_force = nullptr) {
  if (!forces && !power && !head_force) {
    switch (medium.law) {
      case ForceLaw::seed:
        return fast_wrench<ForceLaw::seed>(g, c, head, j, vx, vy, w);
      case ForceLaw::friction:
        return fast_wrench<ForceLaw::friction>(g, c, head, j, vx, vy, w);
      case ForceLaw::low_reynolds:
        return fast_wrench<ForceLaw::low_reynolds>(g, c, head, j, vx, vy, w);
    }
  }
  Wrench<T> total;
  const Eigen::Vector2d& ref = g.centroid[j];
  const Node* n = &g.node[std::size_t(j) * g.nodes];
  double p = 0.0;
  auto one = [&](const Node& node, bool is_head) {
    const double dx = node.x - ref.x(), dy = node.y - ref.y();
    const T ux = node.vx + vx - w * dy;
    const T uy = node.vy + vy + w * dx;
    const T u_t = ux * node.c + uy * node.sn;
    const T u_n = -ux * node.sn + uy * node.c;
    T fx, fy;
    if (is_head) {
      const Eigen::Matrix<T, 2, 1> f = head->force(medium.law, c, u_t, u_n, node.c, node.sn);
      fx = f(0);
      fy = f(1);
    } else {
      const Eigen::Matrix<T, 2, 1> f = element_force(medium.law, c, u_t, u_n);
      fx = node.area * (f(0) * node.c - f(1) * node.sn);
      fy = node.area * (f(0) * node.sn + f(1) * node.c);
    }
    total.fx += fx;
    total.fy += fy;
    total.m += dx * fy - dy * fx;
    if constexpr (std::is_same_v<T, double>) {
      if (power) p -= fx * ux + fy * uy;
      if (forces && !is_head) forces->emplace_back(fx, fy);
      if (head_force && is_head) *head_force = {fx, fy};
    }
  };
  for (int i = 0; i < g.nodes; ++i) one(n[i], false);
  if (head) one(g.head[j], true);
  if (power) *power = p;
  return total;
}

// Crossing of zero from below to above between samples j and j+1 of a periodic sequence, refined on
// the cubic through samples j−1 … j+2 (fourth-order accurate in the sample spacing).
double refine_crossing(const std::vector<double>& v, int j) {
  const int m = int(v.size());
  auto at = [&](int k) { return v[std::size_t(((k % m) + m) % m)]; };
  const double p0 = at(j - 1), p1 = at(j), p2 = at(j + 1), p3 = at(j + 2);
  auto cubic = [&](double u) {  // Lagrange through u = −1, 0, 1, 2
    return -p0 * u * (u - 1) * (u - 2) / 6 + p1 * (u + 1) * (u - 1) * (u - 2) / 2 -
           p2 * (u + 1) * u * (u - 2) / 2 + p3 * (u + 1) * u * (u - 1) / 6;
  };
  double lo = 0.0, hi = 1.0;
  for (int iteration = 0; iteration < 60; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    (cubic(mid) <= 0.0 ? lo : hi) = mid;
  }
  return j + 0.5 * (lo + hi);
}

// Onset (rise above zero) and offset of the longest positive interval of a periodic sequence, in
// cycles in [0, 1); none when it never changes sign.
std::pair<std::optional<double>, std::optional<double>> activation_interval(
    const std::vector<double>& v) {
  const int m = int(v.size());
  std::vector<double> ups, downs;
  for (int j = 0; j < m; ++j) {
    const double a = v[j], b = v[(j + 1) % m];
    if (a <= 0.0 && b > 0.0) ups.push_back(refine_crossing(v, j));
    if (a > 0.0 && b <= 0.0) {
      std::vector<double> negated(v.size());
      for (int k = 0; k < m; ++k) negated[k] = -v[k];
      downs.push_back(refine_crossing(negated, j));
    }
  }
  if (ups.empty() || downs.empty()) return {std::nullopt, std::nullopt};
  double best_length = -1.0, onset = 0.0, offset = 0.0;
  for (double up : ups) {
    double next_down = std::numeric_limits<double>::infinity();
    for (double down : downs) {
      const double d = down > up ? down : down + m;
      next_down = std::min(next_down, d);
    }
    if (next_down - up > best_length) {
      best_length = next_down - up;
      onset = up;
      offset = next_down;
    }
  }
  auto cycles = [&](double samples) {
    const double c = samples / m;
    return c - std::floor(c);
  };
  return {cycles(onset), cycles(offset)};
}

void fill_outputs(const Sampling& g, const Medium& medium, const LawCoefficients<double>& c,
                  const std::optional<HeadDrag>& head, const Body& body, const PropulsionOptions& o,
                  Propulsion& result) {
  const int m = g.phases, nb = g.boundaries;
  result.torque.name = "torque";
  result.torque.units = "N m";
  result.torque.sign_convention = core::kTorqueSign;
  result.torque.positions_s_m = g.boundary_s;
  for (int j = 0; j < m; ++j) result.torque.times_s.push_back(g.period_s * j / m);
  result.torque.values = core::RowMatrix::Zero(m, nb);
  result.torque_head = result.torque;
  result.torque_head.name = "torque_head_side";
  double power = 0.0, max_tau = 0.0, max_diff = 0.0;
  std::vector<Eigen::Vector2d> forces;
  for (int j = 0; j < m; ++j) {
    forces.clear();
    const double vx = result.surge_m_s.empty() ? result.v_x_m_s : result.surge_m_s[j];
    const double vy = result.sway_m_s.empty() ? 0.0 : result.sway_m_s[j];
    const double w = result.yaw_rate_rad_s.empty() ? 0.0 : result.yaw_rate_rad_s[j];
    double p = 0.0;
    Eigen::Vector2d head_force = Eigen::Vector2d::Zero();
    phase_wrench<double>(g, medium, c, head, j, vx, vy, w, &forces, &p, &head_force);
    power += p / m;
    // τ_tail(s_b) = Σ_{nodes beyond s_b} (r_i − r_b) × F_i: suffix sums per element, coordinates
    // relative to the centroid to keep the cancellation small.
    const Eigen::Vector2d ref = g.centroid[j];
    const Node* n = &g.node[std::size_t(j) * g.nodes];
    const int per = o.gauss_points;
    double sm = 0.0, sfx = 0.0, sfy = 0.0;
    for (int b = nb - 1; b >= 0; --b) {
      if (b < nb - 1) {
        for (int q = 0; q < per; ++q) {
          const int i = b * per + q;
          const double dx = n[i].x - ref.x(), dy = n[i].y - ref.y();
          sm += dx * forces[i].y() - dy * forces[i].x();
          sfx += forces[i].x();
          sfy += forces[i].y();
        }
      }
      const Eigen::Vector2d rb = g.bound[std::size_t(j) * nb + b] - ref;
      result.torque.values(j, b) = sm - rb.x() * sfy + rb.y() * sfx;
    }
    // τ_head(s_b) = −Σ_{nodes before s_b, and the head plate} (r_i − r_b) × F_i.
    const Node& h = g.head[j];
    sm = (h.x - ref.x()) * head_force.y() - (h.y - ref.y()) * head_force.x();
    sfx = head_force.x();
    sfy = head_force.y();
    for (int b = 0; b < nb; ++b) {
      if (b > 0) {
        for (int q = 0; q < per; ++q) {
          const int i = (b - 1) * per + q;
          const double dx = n[i].x - ref.x(), dy = n[i].y - ref.y();
          sm += dx * forces[i].y() - dy * forces[i].x();
          sfx += forces[i].x();
          sfy += forces[i].y();
        }
      }
      const Eigen::Vector2d rb = g.bound[std::size_t(j) * nb + b] - ref;
      result.torque_head.values(j, b) = -(sm - rb.x() * sfy + rb.y() * sfx);
    }
  }
  for (int j = 0; j < m; ++j) {
    for (int b = 0; b < nb; ++b) {
      max_tau = std::max(max_tau, std::abs(result.torque.values(j, b)));
      max_diff = std::max(max_diff,
                          std::abs(result.torque.values(j, b) - result.torque_head.values(j, b)));
    }
  }
  result.side_mismatch = max_tau > 0.0 ? max_diff / max_tau : 0.0;
  result.power_w = power;
  result.mass_kg = body.mass_kg();
  result.cost_of_transport =
      result.v_x_m_s > 0.0 ? power / (result.mass_kg * core::kStandardGravity_m_s2 * result.v_x_m_s)
                           : kNaN;

  // Activation per side: the left side is active while τ > 0 (τ shortens the left side).
  auto side_timing = [&](int b, bool left) {
    std::vector<double> tau(m);
    for (int j = 0; j < m; ++j) tau[j] = (left ? 1.0 : -1.0) * result.torque.values(j, b);
    SideTiming timing;
    const double s = g.boundary_s[b];
    const double sigma =
        g.sigma_max_convex_left + (left ? 0.0 : 0.5 * g.arc_speed_m_s * g.period_s);
    const double t_convex = (sigma + s) / g.arc_speed_m_s;
    const double cycles = t_convex / g.period_s;
    timing.max_convex_phase = cycles - std::floor(cycles);
    const auto [on, off] = activation_interval(tau);
    timing.onset_phase = on;
    timing.offset_phase = off;
    if (on) {
      timing.phase_lag = core::phase_lag_cycles(*on * g.period_s, t_convex, g.period_s);
    }
    return timing;
  };
  auto boundary_index = [&](double s) {
    int best = 0;
    for (int b = 1; b < nb; ++b) {
      if (std::abs(g.boundary_s[b] - s) < std::abs(g.boundary_s[best] - s)) best = b;
    }
    return best;
  };
  double s_lo = std::numeric_limits<double>::infinity(), s_hi = -s_lo;
  for (double p : o.positions_svl) {
    PositionPrediction pp;
    pp.s_svl = p;
    pp.s_m = p * o.svl_over_length * body.length_m;
    const int b = boundary_index(pp.s_m);
    pp.left = side_timing(b, true);
    pp.right = side_timing(b, false);
    result.positions.push_back(pp);
    s_lo = std::min(s_lo, pp.s_m);
    s_hi = std::max(s_hi, pp.s_m);
  }
  // Torque wave speed: slope of the (unwrapped) left onset time along s over the span of the
  // requested positions; the curvature wave travels along s at the arc speed c_s exactly.
  result.v_torque_over_v_curvature = kNaN;
  std::vector<double> ss, ts;
  for (int b = 0; b < nb; ++b) {
    const double s = g.boundary_s[b];
    if (s < s_lo - 1e-12 || s > s_hi + 1e-12) continue;
    const SideTiming timing = side_timing(b, true);
    if (!timing.onset_phase) {
      ss.clear();
      break;
    }
    double t = *timing.onset_phase;
    if (!ts.empty()) t += std::round(ts.back() - t);  // unwrap: neighbours within half a cycle
    ss.push_back(s);
    ts.push_back(t);
  }
  if (ss.size() >= 2) {
    double ms = 0, mt = 0;
    for (std::size_t i = 0; i < ss.size(); ++i) ms += ss[i], mt += ts[i];
    ms /= double(ss.size());
    mt /= double(ss.size());
    double sst = 0, sss = 0;
    for (std::size_t i = 0; i < ss.size(); ++i) {
      sst += (ss[i] - ms) * (ts[i] - mt);
      sss += (ss[i] - ms) * (ss[i] - ms);
    }
    const double slope_cycles_per_m = sst / sss;
    if (slope_cycles_per_m != 0.0) {
      const double v_torque = 1.0 / (slope_cycles_per_m * g.period_s);
      result.v_torque_over_v_curvature = v_torque / g.arc_speed_m_s;
    }
  }
}

}  // namespace

BodySample sample_body(const Body& body, const WaveSpec& wave, double s_m, double t_s) {
  const core::BodyWave bw(body.length_m, wave.a_over_lambda, wave.xi, wave.f_hz);
  const ArcInverse inverse(bw);
  const double c_s = bw.arc_per_wavelength() * bw.wave_speed_m_s();
  const double x = inverse.x(c_s * t_s - s_m);
  const double phase = inverse.k() * x;
  const double theta = std::atan(inverse.slope() * std::cos(phase));
  const double mirror = wave.mirror ? -1.0 : 1.0;
  return {x - bw.wave_speed_m_s() * t_s, mirror * bw.amplitude_m() * std::sin(phase),
          c_s * std::cos(theta) - bw.wave_speed_m_s(), mirror * c_s * std::sin(theta),
          mirror * theta};
}

std::string_view to_string(Termination termination) {
  switch (termination) {
    case Termination::converged:
      return "converged";
    case Termination::no_root:
      return "no_root";
    case Termination::not_converged:
      return "not_converged";
  }
  return "not_converged";
}

void validate(const PropulsionOptions& o) {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw core::InputError("", field, core::format_value(value), rule);
  };
  require(o.elements >= 1 && o.elements <= 100000, "elements", o.elements,
          "must be in [1, 100000]");
  require(o.gauss_points >= 1 && o.gauss_points <= 16, "gauss_points", o.gauss_points,
          "must be in [1, 16]");
  require(o.phases >= 4 && o.phases <= 100000, "phases", o.phases, "must be in [4, 100000]");
  require(std::isfinite(o.tolerance) && o.tolerance > 0.0, "tolerance", o.tolerance,
          "must be finite and > 0");
  require(std::isfinite(o.eta_min) && std::isfinite(o.eta_max) && o.eta_min < o.eta_max, "eta_min",
          o.eta_min, "must be finite and below eta_max");
  require(o.max_iterations >= 1, "max_iterations", o.max_iterations, "must be >= 1");
  require(std::isfinite(o.svl_over_length) && o.svl_over_length > 0.0 && o.svl_over_length <= 1.0,
          "svl-over-length", o.svl_over_length, "must be in (0, 1]");
  for (double p : o.positions_svl) {
    require(std::isfinite(p) && p >= 0.0 && p * o.svl_over_length <= 1.0, "positions-svl", p,
            "must be finite, >= 0 and on the body (s_svl * svl_over_length <= 1)");
  }
}

double mean_thrust(const Medium& medium, const Body& body, const WaveSpec& wave,
                   const PropulsionOptions& options, double v_x_m_s) {
  validate(medium);
  validate(body);
  validate(wave);
  validate(options);
  const Sampling g = sample(body, wave, options);
  const LawCoefficients<double> c = effective_coefficients(medium);
  std::optional<HeadDrag> head;
  if (body.head_drag > 0.0) head = HeadDrag{body.head_drag, body.width_m * body.width_m};
  double sum = 0.0;
  for (int j = 0; j < g.phases; ++j) {
    sum += phase_wrench<double>(g, medium, c, head, j, v_x_m_s, 0.0, 0.0).fx;
  }
  return sum / g.phases;
}

Propulsion solve_propulsion(const Medium& medium, const Body& body, const WaveSpec& wave,
                            const PropulsionOptions& o) {
  validate(medium);
  validate(body);
  validate(wave);
  validate(o);
  const Sampling g = sample(body, wave, o);
  const LawCoefficients<double> c = effective_coefficients(medium);
  std::optional<HeadDrag> head;  // effects, chosen once
  if (body.head_drag > 0.0) head = HeadDrag{body.head_drag, body.width_m * body.width_m};
  const bool recoil = o.recoil;

  Propulsion result;
  result.lambda_m = g.lambda_m;
  result.lambda_over_length = g.lambda_m / body.length_m;
  result.v_w_m_s = g.wave_speed_m_s;
  const double v_w = g.wave_speed_m_s;
  // Force scale: the body moving broadside at the wave speed.
  const double broadside = std::abs(element_force(medium.law, c, 0.0, v_w)(1)) * g.total_area_m2;
  int evaluations = 0;

  // Steady forward speed: Brent on η for the cycle-mean thrust. With recoil it only provides the
  // Newton start (and the no-root verdict), so it runs on 16 of the phases.
  const int stride = recoil ? std::max(1, g.phases / 16) : 1;
  auto thrust = [&](double eta) {
    double sum = 0.0;
    int used = 0;
    for (int j = 0; j < g.phases; j += stride, ++used) {
      sum += phase_wrench<double>(g, medium, c, head, j, eta * v_w, 0.0, 0.0).fx;
    }
    evaluations += used;
    return sum / (used * broadside);
  };
  const RootResult root =
      find_root_bracketed(thrust, o.eta_min, o.eta_max, 0.125, o.tolerance, o.max_iterations);
  result.iterations = root.iterations;
  if (!root.found) {
    result.termination = Termination::no_root;
    result.message = fmt::format(
        "no forward speed balances the thrust for eta in [{}, {}] (net thrust/broadside force "
        "{:.3g} at eta_min, {:.3g} at eta_max)",
        o.eta_min, o.eta_max, root.f_low, root.f_high);
    result.eta = kNaN;
    result.speed_bl_per_cycle = kNaN;
    result.force_evaluations = evaluations;
    return result;
  }
  result.eta = root.x;
  result.v_x_m_s = root.x * v_w;

  if (recoil) {
    // Per phase, Newton on z = (v_x, v_y, ω L) / v_w for r = (F_x, F_y, M / L) / broadside = 0,
    // Jacobian by forward-mode automatic differentiation (Jets), continuation from the previous
    // phase, backtracking on |r|.
    using Jet = ceres::Jet<double, 3>;
    const LawCoefficients<Jet> cj{Jet(c.c_s),   Jet(c.c_f),    Jet(c.c_l),
                                  Jet(c.gamma), Jet(c.c_perp), Jet(c.c_par)};
    const double length = body.length_m;
    auto residual = [&](int j, const Eigen::Vector3d& z) {
      ++evaluations;
      const Wrench<double> wr =
          phase_wrench<double>(g, medium, c, head, j, z(0) * v_w, z(1) * v_w, z(2) * v_w / length);
      Eigen::Vector3d out;
      out(0) = wr.fx / broadside;
      out(1) = wr.fy / broadside;
      out(2) = wr.m / (length * broadside);
      return out;
    };
    Eigen::Vector3d z;
    z(0) = result.eta;
    z(1) = 0.0;
    z(2) = 0.0;
    double sum_vx = 0.0;
    result.max_force_residual = 0.0;
    result.max_torque_residual = 0.0;
    bool all_converged = true;
    for (int j = 0; j < g.phases; ++j) {
      Eigen::Vector3d r = residual(j, z);
      int iteration = 0;
      for (; iteration < o.max_iterations && r.lpNorm<Eigen::Infinity>() > o.tolerance;
           ++iteration) {
        ++evaluations;
        const Wrench<Jet> wj = phase_wrench<Jet>(g, medium, cj, head, j, Jet(z(0) * v_w, 0),
                                                 Jet(z(1) * v_w, 1), Jet(z(2) * v_w / length, 2));
        Eigen::Matrix3d jac;
        jac.row(0) = wj.fx.v.transpose();
        jac.row(1) = wj.fy.v.transpose();
        jac.row(2) = wj.m.v.transpose() / length;
        jac.col(0) *= v_w;
        jac.col(1) *= v_w;
        jac.col(2) *= v_w / length;
        jac /= broadside;
        const Eigen::Vector3d step = jac.fullPivLu().solve(-r);
        if (!step.allFinite()) break;
        double alpha = 1.0;
        Eigen::Vector3d trial = z + step, r_trial = residual(j, trial);
        for (int halving = 0; halving < 30 && r_trial.norm() > (1.0 - 1e-4 * alpha) * r.norm();
             ++halving) {
          alpha *= 0.5;
          trial = z + alpha * step;
          r_trial = residual(j, trial);
        }
        z = trial;
        r = r_trial;
      }
      result.iterations += iteration;
      if (!(r.lpNorm<Eigen::Infinity>() <= o.tolerance)) all_converged = false;
      result.max_force_residual = std::max(result.max_force_residual, std::hypot(r(0), r(1)));
      result.max_torque_residual = std::max(result.max_torque_residual, std::abs(r(2)));
      result.surge_m_s.push_back(z(0) * v_w);
      result.sway_m_s.push_back(z(1) * v_w);
      result.yaw_rate_rad_s.push_back(z(2) * v_w / length);
      sum_vx += z(0) * v_w;
    }
    result.v_x_m_s = sum_vx / g.phases;
    result.eta = result.v_x_m_s / v_w;
    if (!all_converged) {
      result.termination = Termination::not_converged;
      result.message = fmt::format(
          "recoil: net force and torque did not reach the tolerance {} at every phase (largest "
          "force residual {:.3g}, torque residual {:.3g}, relative to the broadside force)",
          o.tolerance, result.max_force_residual, result.max_torque_residual);
    }
  } else {
    result.max_force_residual = std::abs(root.f);
  }
  if (result.message.empty()) {
    result.termination = Termination::converged;
    result.message =
        recoil ? fmt::format(
                     "converged: steady eta by Brent in {} iterations, then "
                     "surge, sway and yaw per phase (Newton)",
                     root.iterations)
               : fmt::format("converged: steady eta by Brent in {} iterations", root.iterations);
  }
  result.speed_bl_per_cycle = result.eta * g.lambda_m / body.length_m;
  fill_outputs(g, medium, c, head, body, o, result);
  result.force_evaluations = evaluations;
  return result;
}

}  // namespace scincus::rft
