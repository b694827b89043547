// The outputs pass of solve_propulsion: power, the torque field from both sides, activation per
// side and position, and the torque wave's speed.
#include "rft_model/propulsion_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "core/phase.hpp"
#include "core/units.hpp"

namespace scincus::rft {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Crossing of zero from below to above between samples j and j+1 of a periodic sequence, refined on
// the cubic through samples j−1 … j+2 (fourth-order accurate in the sample spacing).
double refine_crossing(const std::vector<double>& v, int j) {
  const int m = int(v.size());
  auto at = [&](int k) { return v[std::size_t(((k % m) + m) % m)]; };
  const double p0 = at(j - 1), p1 = at(j), p2 = at(j + 1), p3 = at(j + 2);
  // Lagrange cubic through u = −1, 0, 1, 2 in monomial form c0 + c1 u + c2 u² + c3 u³.
  const double c0 = p1, c1 = -p0 / 3 - p1 / 2 + p2 - p3 / 6, c2 = p0 / 2 - p1 + p2 / 2,
               c3 = -p0 / 6 + p1 / 2 - p2 / 2 + p3 / 6;
  auto cubic = [&](double u) { return c0 + u * (c1 + u * (c2 + u * c3)); };
  // Safeguarded Newton on [0, 1] (cubic(0) ≤ 0 < cubic(1)): a step leaving the bracket bisects.
  double lo = 0.0, hi = 1.0, u = p1 / (p1 - p2);
  for (int iteration = 0; iteration < 60; ++iteration) {
    const double f = cubic(u);
    (f <= 0.0 ? lo : hi) = u;
    const double df = c1 + u * (2 * c2 + 3 * u * c3);
    double next = df != 0.0 ? u - f / df : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - u) <= 1e-15 || hi - lo <= 1e-15) {
      u = next;
      break;
    }
    u = next;
  }
  return j + u;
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

// The torque fields (tail and head side): names, units, positions, times, values zero.
void init_torque_fields(const Sampling& g, Propulsion& result) {
  const int m = g.phases, nb = g.boundaries;
  result.torque.name = "torque";
  result.torque.units = "N m";
  result.torque.sign_convention = core::kTorqueSign;
  result.torque.positions_s_m = g.boundary_s;
  result.torque.times_s.clear();
  for (int j = 0; j < m; ++j) result.torque.times_s.push_back(g.period_s * j / m);
  result.torque.values = core::RowMatrix::Zero(m, nb);
  result.torque_head = result.torque;
  result.torque_head.name = "torque_head_side";
}

// Phase j's row of the tail-side torque from the node forces fx, fy of its wrench.
void tail_torque(const Sampling& g, int j, int per, const Eigen::ArrayXd& fx,
                 const Eigen::ArrayXd& fy, core::Field& torque) {
  const int nb = g.boundaries;
  // τ_tail(s_b) = Σ_{nodes beyond s_b} (r_i − r_b) × F_i: suffix sums per element, coordinates
  // relative to the centroid to keep the cancellation small.
  const std::size_t base = std::size_t(j) * std::size_t(g.nodes);
  const double* ndx = g.dx.data() + base;
  const double* ndy = g.dy.data() + base;
  double sm = 0.0, sfx = 0.0, sfy = 0.0;
  for (int b = nb - 1; b >= 0; --b) {
    if (b < nb - 1) {
      for (int q = 0; q < per; ++q) {
        const int i = b * per + q;
        sm += ndx[i] * fy(i) - ndy[i] * fx(i);
        sfx += fx(i);
        sfy += fy(i);
      }
    }
    const Eigen::Vector2d& rb = g.bound[std::size_t(j) * nb + b];
    torque.values(j, b) = sm - rb.x() * sfy + rb.y() * sfx;
  }
}

// Phase j's row of the head-side torque from the node forces and the head plate's force.
void head_torque(const Sampling& g, int j, int per, const Eigen::ArrayXd& fx,
                 const Eigen::ArrayXd& fy, const Eigen::Vector2d& head_force,
                 core::Field& torque_head) {
  const int nb = g.boundaries;
  const std::size_t base = std::size_t(j) * std::size_t(g.nodes);
  const double* ndx = g.dx.data() + base;
  const double* ndy = g.dy.data() + base;
  // τ_head(s_b) = −Σ_{nodes before s_b, and the head plate} (r_i − r_b) × F_i.
  const BodyPoint& h = g.head[std::size_t(j)];
  double sm = h.x * head_force.y() - h.y * head_force.x();
  double sfx = head_force.x();
  double sfy = head_force.y();
  for (int b = 0; b < nb; ++b) {
    if (b > 0) {
      for (int q = 0; q < per; ++q) {
        const int i = (b - 1) * per + q;
        sm += ndx[i] * fy(i) - ndy[i] * fx(i);
        sfx += fx(i);
        sfy += fy(i);
      }
    }
    const Eigen::Vector2d& rb = g.bound[std::size_t(j) * nb + b];
    torque_head.values(j, b) = -(sm - rb.x() * sfy + rb.y() * sfx);
  }
}

// Per phase, the wrench of the solved motion (returned), its power (the cycle mean to
// result.power_w) and the torque from both sides.
std::vector<Eigen::Vector3d> phase_wrenches(const Sampling& g, WrenchKernel& kernel,
                                            const PropulsionOptions& o, Propulsion& result) {
  std::vector<Eigen::Vector3d> net(std::size_t(g.phases));
  const int m = g.phases;
  double power = 0.0;
  for (int j = 0; j < m; ++j) {
    const double vx = result.surge_m_s.empty() ? result.v_x_m_s : result.surge_m_s[j];
    const double vy = result.sway_m_s.empty() ? 0.0 : result.sway_m_s[j];
    const double w = result.yaw_rate_rad_s.empty() ? 0.0 : result.yaw_rate_rad_s[j];
    const Wrench total = kernel.wrench(j, vx, vy, w);
    net[std::size_t(j)] = {total.fx, total.fy, total.m};
    power += kernel.power() / m;
    const Eigen::ArrayXd& fx = kernel.node_fx();
    const Eigen::ArrayXd& fy = kernel.node_fy();
    const Eigen::Vector2d head_force = kernel.head_force();
    tail_torque(g, j, o.gauss_points, fx, fy, result.torque);
    head_torque(g, j, o.gauss_points, fx, fy, head_force, result.torque_head);
  }
  result.power_w = power;
  return net;
}

// max |τ_tail − τ_head| / max |τ_tail| (zero when the torque is).
double side_mismatch(const Sampling& g, const Propulsion& result) {
  const int m = g.phases, nb = g.boundaries;
  double max_tau = 0.0, max_diff = 0.0;
  for (int j = 0; j < m; ++j) {
    for (int b = 0; b < nb; ++b) {
      max_tau = std::max(max_tau, std::abs(result.torque.values(j, b)));
      max_diff = std::max(max_diff,
                          std::abs(result.torque.values(j, b) - result.torque_head.values(j, b)));
    }
  }
  return max_tau > 0.0 ? max_diff / max_tau : 0.0;
}

// The body's mass and the cost of transport P / (m g v̄_x), NaN when v̄_x ≤ 0.
void set_cost_of_transport(const Body& body, Propulsion& result) {
  const double power = result.power_w;
  result.mass_kg = body.mass_kg();
  result.cost_of_transport =
      result.v_x_m_s > 0.0 ? power / (result.mass_kg * core::kStandardGravity_m_s2 * result.v_x_m_s)
                           : kNaN;
}

// Activation per side: the left side is active while τ > 0 (τ shortens the left side).
SideTiming side_timing(const Sampling& g, const core::Field& torque, int b, bool left) {
  const int m = g.phases;
  std::vector<double> tau(m);
  for (int j = 0; j < m; ++j) tau[j] = (left ? 1.0 : -1.0) * torque.values(j, b);
  SideTiming timing;
  const double s = g.boundary_s[b];
  const double sigma = g.sigma_max_convex_left + (left ? 0.0 : 0.5 * g.arc_speed_m_s * g.period_s);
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
}

// The element boundary nearest s (the first of equally near ones).
int boundary_index(const Sampling& g, double s) {
  const int nb = g.boundaries;
  int best = 0;
  for (int b = 1; b < nb; ++b) {
    if (std::abs(g.boundary_s[b] - s) < std::abs(g.boundary_s[best] - s)) best = b;
  }
  return best;
}

// Both sides' timing at each requested position (result.positions). Returns the span of the
// positions along s, m.
std::pair<double, double> predict_positions(const Sampling& g, const Body& body,
                                            const PropulsionOptions& o, Propulsion& result) {
  result.positions.clear();
  double s_lo = std::numeric_limits<double>::infinity(), s_hi = -s_lo;
  for (double p : o.positions_svl) {
    PositionPrediction pp;
    pp.s_svl = p;
    pp.s_m = p * o.svl_over_length * body.length_m;
    const int b = boundary_index(g, pp.s_m);
    pp.left = side_timing(g, result.torque, b, true);
    pp.right = side_timing(g, result.torque, b, false);
    result.positions.push_back(pp);
    s_lo = std::min(s_lo, pp.s_m);
    s_hi = std::max(s_hi, pp.s_m);
  }
  return {s_lo, s_hi};
}

// v_torque / v_curvature over the span [s_lo, s_hi] of the positions; NaN when the torque has
// no travelling onset there.
double torque_wave_speed_ratio(const Sampling& g, const core::Field& torque, double s_lo,
                               double s_hi) {
  const int nb = g.boundaries;
  // Torque wave speed: slope of the (unwrapped) left onset time along s over the span of the
  // requested positions; the curvature wave travels along s at the arc speed c_s exactly.
  double ratio = kNaN;
  std::vector<double> ss, ts;
  for (int b = 0; b < nb; ++b) {
    const double s = g.boundary_s[b];
    if (s < s_lo - 1e-12 || s > s_hi + 1e-12) continue;
    const SideTiming timing = side_timing(g, torque, b, true);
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
      ratio = v_torque / g.arc_speed_m_s;
    }
  }
  return ratio;
}

}  // namespace

std::vector<Eigen::Vector3d> fill_outputs(const Sampling& g, WrenchKernel& kernel, const Body& body,
                                          const PropulsionOptions& o, Propulsion& result) {
  init_torque_fields(g, result);
  std::vector<Eigen::Vector3d> net = phase_wrenches(g, kernel, o, result);
  result.side_mismatch = side_mismatch(g, result);
  set_cost_of_transport(body, result);
  const auto [s_lo, s_hi] = predict_positions(g, body, o, result);
  result.v_torque_over_v_curvature = torque_wave_speed_ratio(g, result.torque, s_lo, s_hi);
  return net;
}

}  // namespace scincus::rft
