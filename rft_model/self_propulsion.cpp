#include "rft_model/self_propulsion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "core/error.hpp"
#include "core/memory_budget.hpp"
#include "core/phase.hpp"
#include "core/units.hpp"
#include "rft_model/effects.hpp"
#include "rft_model/phase_balance.hpp"
#include "rft_model/root_finding.hpp"
#include "rft_model/wrench_kernel.hpp"

namespace scincus::rft {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

SamplingOptions sampling_options(const Body& body, const PropulsionOptions& o) {
  SamplingOptions s;
  s.elements = o.elements;
  s.gauss_points = o.gauss_points;
  s.phases = o.phases;
  for (double p : o.positions_svl) s.boundaries_s.push_back(p * o.svl_over_length * body.length_m);
  return s;
}

std::optional<HeadDrag> head_effect(const Body& body) {
  if (!(body.head_drag > 0.0)) return std::nullopt;
  return HeadDrag{body.head_drag, body.width_m * body.width_m};
}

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

// Outputs from the solved motion. Returns, per phase, the net wrench (F_x, F_y, M) the final
// motion leaves, N and N·m: with recoil, the measured residual of the balance.
std::vector<Eigen::Vector3d> fill_outputs(const Sampling& g, WrenchKernel& kernel, const Body& body,
                                          const PropulsionOptions& o, Propulsion& result) {
  std::vector<Eigen::Vector3d> net(std::size_t(g.phases));
  const int m = g.phases, nb = g.boundaries;
  result.torque.name = "torque";
  result.torque.units = "N m";
  result.torque.sign_convention = core::kTorqueSign;
  result.torque.positions_s_m = g.boundary_s;
  result.torque.times_s.clear();
  result.positions.clear();
  for (int j = 0; j < m; ++j) result.torque.times_s.push_back(g.period_s * j / m);
  result.torque.values = core::RowMatrix::Zero(m, nb);
  result.torque_head = result.torque;
  result.torque_head.name = "torque_head_side";
  double power = 0.0, max_tau = 0.0, max_diff = 0.0;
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
    // τ_tail(s_b) = Σ_{nodes beyond s_b} (r_i − r_b) × F_i: suffix sums per element, coordinates
    // relative to the centroid to keep the cancellation small.
    const std::size_t base = std::size_t(j) * std::size_t(g.nodes);
    const double* ndx = g.dx.data() + base;
    const double* ndy = g.dy.data() + base;
    const int per = o.gauss_points;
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
      result.torque.values(j, b) = sm - rb.x() * sfy + rb.y() * sfx;
    }
    // τ_head(s_b) = −Σ_{nodes before s_b, and the head plate} (r_i − r_b) × F_i.
    const BodyPoint& h = g.head[std::size_t(j)];
    sm = h.x * head_force.y() - h.y * head_force.x();
    sfx = head_force.x();
    sfy = head_force.y();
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
  return net;
}

}  // namespace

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
  require_memory(o);
}

void require_memory(const PropulsionOptions& o) {
  // The sampled wave holds six doubles per node and phase; the requested positions add element
  // boundaries (their torque, two fields, phases × positions); the force kernel about 30 arrays
  // per node. A sweep solves one value at a time, so this is also a sweep's peak.
  const double positions = double(o.positions_svl.size());
  const double nodes = (double(o.elements) + positions + 1.0) * double(o.gauss_points);
  const double phases = double(o.phases);
  core::MemoryEstimate estimate;
  estimate.add(fmt::format("body samples, {:.0f} phases × {:.0f} nodes", phases, nodes),
               phases * nodes, 6 * 8.0);
  estimate.add("torque at the positions", phases * (positions + 1.0), 16.0 + 2 * 8.0);
  estimate.add("force kernel", nodes, 30 * 8.0);
  estimate.add("recoil per phase", phases, 12 * 8.0);
  // The setting named is the one furthest above its default (32 elements, 64 phases).
  if (double(o.elements) / 32.0 >= phases / 64.0) {
    estimate.require_fits("", "elements", std::to_string(o.elements));
  } else {
    estimate.require_fits("", "phases", std::to_string(o.phases));
  }
}

double mean_thrust(const Medium& medium, const Body& body, const WaveSpec& wave,
                   const PropulsionOptions& options, double v_x_m_s) {
  validate(medium);
  validate(body);
  validate(wave);
  validate(options);
  const Sampling g = sample_wave(body, wave, sampling_options(body, options));
  WrenchKernel kernel(g, medium.law, effective_coefficients(medium), head_effect(body));
  double sum = 0.0;
  for (int j = 0; j < g.phases; ++j) sum += kernel.wrench(j, v_x_m_s, 0.0, 0.0).fx;
  return sum / g.phases;
}

Propulsion solve_propulsion(const Medium& medium, const Body& body, const WaveSpec& wave,
                            const PropulsionOptions& o) {
  validate(medium);
  validate(body);
  validate(wave);
  validate(o);
  const Sampling g = sample_wave(body, wave, sampling_options(body, o));
  const LawCoefficients<double> c = effective_coefficients(medium);
  WrenchKernel kernel(g, medium.law, c, head_effect(body));  // effects, chosen once
  const bool recoil = o.recoil;

  Propulsion result;
  result.lambda_m = g.lambda_m;
  result.lambda_over_length = g.lambda_m / body.length_m;
  result.v_w_m_s = g.wave_speed_m_s;
  const double v_w = g.wave_speed_m_s;
  // Force scale: the body moving broadside at the wave speed.
  const double broadside = std::abs(element_force(medium.law, c, 0.0, v_w)(1)) * g.total_area_m2;

  // Steady forward speed: Brent on η for the cycle-mean thrust. With recoil it only provides the
  // Newton start at the first phase (and the no-root verdict), so it runs on 8 of the phases and
  // to a looser tolerance: Newton then solves each phase to the full one.
  const int stride = recoil ? std::max(1, g.phases / 8) : 1;
  auto thrust = [&](double eta) {
    double sum = 0.0;
    int used = 0;
    for (int j = 0; j < g.phases; j += stride, ++used) sum += kernel.wrench(j, eta * v_w, 0, 0).fx;
    return sum / (used * broadside);
  };
  const double steady_tolerance = recoil ? std::max(o.tolerance, 1e-6) : o.tolerance;
  const RootResult root =
      find_root_bracketed(thrust, o.eta_min, o.eta_max, 0.125, steady_tolerance, o.max_iterations);
  result.iterations = root.iterations;
  if (!root.found) {
    result.termination = Termination::no_root;
    result.message = fmt::format(
        "no forward speed balances the thrust for eta in [{}, {}] (net thrust/broadside force "
        "{:.3g} at eta_min, {:.3g} at eta_max)",
        o.eta_min, o.eta_max, root.f_low, root.f_high);
    result.eta = kNaN;
    result.speed_bl_per_cycle = kNaN;
    result.force_evaluations = kernel.evaluations();
    return result;
  }
  result.eta = root.x;
  result.v_x_m_s = root.x * v_w;

  // Recoil: per phase, Newton on z = (v_x, v_y, ω L) / v_w for r = (F_x, F_y, M / L) / broadside
  // = 0, with the kernel's exact Jacobian (same pass as the residual), backtracking on |r|. The
  // start is the cubic extrapolation of the previous phases' solutions (error O(h³) in the phase
  // step). A full step below kAcceptStep is accepted without evaluating its residual (Newton's
  // quadratic convergence leaves ≈ |step|² ≪ tolerance); the outputs pass then measures every
  // phase's residual, and phases above the tolerance are solved again with the residual checked.
  const double length = body.length_m;
  const Eigen::Vector3d column_scale(v_w, v_w, v_w / length);
  const Eigen::Vector3d row_scale(1.0 / broadside, 1.0 / broadside, 1.0 / (length * broadside));
  constexpr double kAcceptStep = 3e-6;
  constexpr std::uint64_t kMultiStartSeed = 0x5C1C0500ull;  // fixed: results are reproducible
  auto residual = [&](int j, const Eigen::Vector3d& z, Eigen::Matrix3d& jacobian) {
    Eigen::Matrix3d d;
    const Wrench wr = kernel.wrench(j, z(0) * v_w, z(1) * v_w, z(2) * v_w / length, &d);
    jacobian = row_scale.asDiagonal() * d * column_scale.asDiagonal();
    return Eigen::Vector3d(wr.fx, wr.fy, wr.m).cwiseProduct(row_scale).eval();
  };
  auto phase_residual = [&](int j) {
    return [&residual, j](const Eigen::Vector3d& z, Eigen::Matrix3d& jacobian) {
      return residual(j, z, jacobian);
    };
  };
  auto newton = [&](int j, Eigen::Vector3d& z, bool accept_small_step) {
    const BalanceSolve s = newton_backtracking(phase_residual(j), z, o.tolerance, o.max_iterations,
                                               accept_small_step ? kAcceptStep : 0.0);
    result.iterations += s.iterations;
    return s.converged;
  };
  auto store = [&](int j, const Eigen::Vector3d& z) {
    result.surge_m_s[std::size_t(j)] = z(0) * v_w;
    result.sway_m_s[std::size_t(j)] = z(1) * v_w;
    result.yaw_rate_rad_s[std::size_t(j)] = z(2) * v_w / length;
  };
  std::vector<Eigen::Vector3d> solutions(std::size_t(recoil ? g.phases : 0));
  if (recoil) {
    result.surge_m_s.resize(std::size_t(g.phases));
    result.sway_m_s.resize(std::size_t(g.phases));
    result.yaw_rate_rad_s.resize(std::size_t(g.phases));
    for (int j = 0; j < g.phases; ++j) {
      const std::size_t n = std::size_t(j);
      Eigen::Vector3d z(result.eta, 0.0, 0.0);
      if (n >= 3) {
        z = 3.0 * solutions[n - 1] - 3.0 * solutions[n - 2] + solutions[n - 3];
      } else if (n == 2) {
        z = 2.0 * solutions[n - 1] - solutions[n - 2];
      } else if (n == 1) {
        z = solutions[0];
      }
      newton(j, z, true);
      solutions[n] = z;
      store(j, z);
    }
  } else {
    result.max_force_residual = std::abs(root.f);
  }
  auto update_mean_speed = [&] {
    if (!recoil) return;
    double sum_vx = 0.0;
    for (double v : result.surge_m_s) sum_vx += v;
    result.v_x_m_s = sum_vx / g.phases;
    result.eta = result.v_x_m_s / v_w;
  };
  update_mean_speed();
  result.speed_bl_per_cycle = result.eta * g.lambda_m / body.length_m;
  std::vector<Eigen::Vector3d> net = fill_outputs(g, kernel, body, o, result);
  if (recoil) {
    // Phases the forward pass left above the tolerance, measured by the outputs pass: Newton again
    // with every residual checked; then, for phases where Newton stalls (docs/rft_model.md, DEM
    // medium), the fallbacks of phase_balance.hpp, counted in the result.
    const int m = g.phases;
    std::vector<char> solved(std::size_t(m), 1);
    std::vector<int> failing;
    for (int j = 0; j < m; ++j) {
      const Eigen::Vector3d r = net[std::size_t(j)].cwiseProduct(row_scale);
      if (r.lpNorm<Eigen::Infinity>() <= o.tolerance) continue;
      solved[std::size_t(j)] = newton(j, solutions[std::size_t(j)], false) ? 1 : 0;
      if (!solved[std::size_t(j)]) failing.push_back(j);
    }
    const bool polished =
        !failing.empty() || std::any_of(net.begin(), net.end(), [&](const Eigen::Vector3d& w) {
          return w.cwiseProduct(row_scale).lpNorm<Eigen::Infinity>() > o.tolerance;
        });
    result.recoil_fallback_phases = int(failing.size());
    auto try_start = [&](int j, const Eigen::Vector3d& start) {
      Eigen::Vector3d z = start;
      const BalanceSolve s =
          local_balance_solve(phase_residual(j), z, o.tolerance, o.max_iterations);
      result.iterations += s.iterations;
      if (s.converged) {
        solutions[std::size_t(j)] = z;
        solved[std::size_t(j)] = 1;
      }
      return s.converged;
    };
    auto wrap = [m](int j) { return ((j % m) + m) % m; };
    // 1. Continuation from solved neighbours, forward and backward in phase, repeated while it
    //    solves more phases: the neighbour's root and its linear extrapolation.
    for (bool progress = !failing.empty(); progress;) {
      progress = false;
      for (int j : failing) {
        if (solved[std::size_t(j)]) continue;
        for (int side : {-1, 1}) {
          const int a = wrap(j + side), b = wrap(j + 2 * side);
          if (!solved[std::size_t(a)]) continue;
          const Eigen::Vector3d& za = solutions[std::size_t(a)];
          if ((solved[std::size_t(b)] && try_start(j, 2.0 * za - solutions[std::size_t(b)])) ||
              try_start(j, za)) {
            progress = true;
            break;
          }
        }
      }
    }
    // 2. The steady motion, then 3. a bounded multi-start around the mean of the solved phases
    //    (box half-widths from their spread), fixed seed per phase.
    Eigen::Vector3d centre(result.eta, 0.0, 0.0), spread(0.25, 0.25, 0.25);
    {
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
      Eigen::Vector3d hi = -lo, sum = Eigen::Vector3d::Zero();
      int count = 0;
      for (int j = 0; j < m; ++j) {
        if (!solved[std::size_t(j)]) continue;
        lo = lo.cwiseMin(solutions[std::size_t(j)]);
        hi = hi.cwiseMax(solutions[std::size_t(j)]);
        sum += solutions[std::size_t(j)];
        ++count;
      }
      if (count > 0) {
        centre = sum / count;
        spread = spread.cwiseMax(0.5 * (hi - lo));
      }
    }
    for (int j : failing) {
      if (solved[std::size_t(j)] || try_start(j, Eigen::Vector3d(result.eta, 0.0, 0.0))) continue;
      const MultiStart ms =
          multi_start(phase_residual(j), solutions[std::size_t(j)], centre, spread,
                      kMultiStartSeed + std::uint64_t(j), o.tolerance, o.max_iterations);
      result.iterations += ms.solve.iterations;
      result.recoil_multistart_starts += ms.starts;
      ++result.recoil_multistart_phases;
      if (ms.solve.converged) solved[std::size_t(j)] = 1;
    }
    for (int j = 0; j < m; ++j) store(j, solutions[std::size_t(j)]);
    if (polished) {
      update_mean_speed();
      result.speed_bl_per_cycle = result.eta * g.lambda_m / body.length_m;
      net = fill_outputs(g, kernel, body, o, result);
    }
    result.max_force_residual = 0.0;
    result.max_torque_residual = 0.0;
    for (const Eigen::Vector3d& w : net) {
      const Eigen::Vector3d r = w.cwiseProduct(row_scale);
      result.max_force_residual = std::max(result.max_force_residual, std::hypot(r(0), r(1)));
      result.max_torque_residual = std::max(result.max_torque_residual, std::abs(r(2)));
    }
    if (!(std::max(result.max_force_residual, result.max_torque_residual) <=
          std::sqrt(2.0) * o.tolerance)) {
      result.termination = Termination::not_converged;
      result.message = fmt::format(
          "recoil: net force and torque did not reach the tolerance {} at every phase (largest "
          "force residual {:.3g}, torque residual {:.3g}, relative to the broadside force; {} "
          "phases needed the fallback, {} the multi-start with {} starts)",
          o.tolerance, result.max_force_residual, result.max_torque_residual,
          result.recoil_fallback_phases, result.recoil_multistart_phases,
          result.recoil_multistart_starts);
    }
  }
  if (result.message.empty()) {
    result.termination = Termination::converged;
    result.message =
        recoil ? fmt::format(
                     "converged: steady eta by Brent in {} iterations, then "
                     "surge, sway and yaw per phase (Newton; {} of {} phases needed the "
                     "fallback, {} of them the multi-start with {} starts)",
                     root.iterations, result.recoil_fallback_phases, g.phases,
                     result.recoil_multistart_phases, result.recoil_multistart_starts)
               : fmt::format("converged: steady eta by Brent in {} iterations", root.iterations);
  }
  result.force_evaluations = kernel.evaluations();
  return result;
}

}  // namespace scincus::rft
