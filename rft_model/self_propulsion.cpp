#include "rft_model/self_propulsion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "core/error.hpp"
#include "core/memory_budget.hpp"
#include "rft_model/effects.hpp"
#include "rft_model/phase_balance.hpp"
#include "rft_model/propulsion_outputs.hpp"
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

namespace {

// The wave's scales: λ, λ / L and the wave speed; the rest of the result is filled by the solve.
Propulsion wave_scales(const Sampling& g, const Body& body) {
  Propulsion result;
  result.lambda_m = g.lambda_m;
  result.lambda_over_length = g.lambda_m / body.length_m;
  result.v_w_m_s = g.wave_speed_m_s;
  return result;
}

// Force scale: the body moving broadside at the wave speed.
double broadside_force(const Medium& medium, const LawCoefficients<double>& c, const Sampling& g) {
  const double v_w = g.wave_speed_m_s;
  return std::abs(element_force(medium.law, c, 0.0, v_w)(1)) * g.total_area_m2;
}

// Steady forward speed: Brent on η for the cycle-mean thrust. With recoil it only provides the
// Newton start at the first phase (and the no-root verdict), so it runs on 8 of the phases and
// to a looser tolerance: Newton then solves each phase to the full one.
RootResult solve_steady(WrenchKernel& kernel, const Sampling& g, const PropulsionOptions& o,
                        double broadside) {
  const bool recoil = o.recoil;
  const double v_w = g.wave_speed_m_s;
  const int stride = recoil ? std::max(1, g.phases / 8) : 1;
  auto thrust = [&](double eta) {
    double sum = 0.0;
    int used = 0;
    for (int j = 0; j < g.phases; j += stride, ++used) sum += kernel.wrench(j, eta * v_w, 0, 0).fx;
    return sum / (used * broadside);
  };
  const double steady_tolerance = recoil ? std::max(o.tolerance, 1e-6) : o.tolerance;
  return find_root_bracketed(thrust, o.eta_min, o.eta_max, 0.125, steady_tolerance,
                             o.max_iterations);
}

// The verdict when no forward speed in [eta_min, eta_max] balances the thrust.
void report_no_root(const RootResult& root, const PropulsionOptions& o, Propulsion& result) {
  result.termination = Termination::no_root;
  result.message = fmt::format(
      "no forward speed balances the thrust for eta in [{}, {}] (net thrust/broadside force "
      "{:.3g} at eta_min, {:.3g} at eta_max)",
      o.eta_min, o.eta_max, root.f_low, root.f_high);
  result.eta = kNaN;
  result.speed_bl_per_cycle = kNaN;
}

// The speed in body lengths per cycle; with recoil, first the mean of the surge over the phases
// (and η from it).
void set_mean_speed(const Sampling& g, const Body& body, bool recoil, Propulsion& result) {
  if (recoil) {
    const double v_w = g.wave_speed_m_s;
    double sum_vx = 0.0;
    for (double v : result.surge_m_s) sum_vx += v;
    result.v_x_m_s = sum_vx / g.phases;
    result.eta = result.v_x_m_s / v_w;
  }
  result.speed_bl_per_cycle = result.eta * g.lambda_m / body.length_m;
}

// Recoil: per phase, Newton on z = (v_x, v_y, ω L) / v_w for r = (F_x, F_y, M / L) / broadside
// = 0, with the kernel's exact Jacobian (same pass as the residual), backtracking on |r|. The
// start is the cubic extrapolation of the previous phases' solutions (error O(h³) in the phase
// step). A full step below kAcceptStep is accepted without evaluating its residual (Newton's
// quadratic convergence leaves ≈ |step|² ≪ tolerance); the outputs pass then measures every
// phase's residual, and phases above the tolerance are solved again with the residual checked.
constexpr double kAcceptStep = 3e-6;
constexpr std::uint64_t kMultiStartSeed = 0x5C1C0500ull;  // fixed: results are reproducible

// The recoil balance of one solve: the scaled residual per phase, the solutions z per phase and
// which of them are solved.
class RecoilBalance {
 public:
  RecoilBalance(WrenchKernel& kernel, const Sampling& g, const Body& body,
                const PropulsionOptions& o, double broadside, Propulsion& result)
      : kernel_(kernel),
        o_(o),
        result_(result),
        m_(g.phases),
        v_w_(g.wave_speed_m_s),
        length_(body.length_m),
        column_scale_(v_w_, v_w_, v_w_ / length_),
        row_scale_(1.0 / broadside, 1.0 / broadside, 1.0 / (length_ * broadside)),
        solutions_(std::size_t(g.phases)),
        solved_(std::size_t(g.phases), 1) {}

  // The forward pass: each phase from the extrapolation of the previous ones (the first from
  // the steady η), the result's surge, sway and yaw rate from the solutions.
  void forward_pass() {
    result_.surge_m_s.resize(std::size_t(m_));
    result_.sway_m_s.resize(std::size_t(m_));
    result_.yaw_rate_rad_s.resize(std::size_t(m_));
    for (int j = 0; j < m_; ++j) {
      const std::size_t n = std::size_t(j);
      Eigen::Vector3d z(result_.eta, 0.0, 0.0);
      if (n >= 3) {
        z = 3.0 * solutions_[n - 1] - 3.0 * solutions_[n - 2] + solutions_[n - 3];
      } else if (n == 2) {
        z = 2.0 * solutions_[n - 1] - solutions_[n - 2];
      } else if (n == 1) {
        z = solutions_[0];
      }
      newton(j, z, true);
      solutions_[n] = z;
      store(j, z);
    }
  }

  // Phases the forward pass left above the tolerance, measured by the outputs pass (net): Newton
  // again with every residual checked; then, for phases where Newton stalls (docs/rft_model.md,
  // DEM medium), the fallbacks of phase_balance.hpp, counted in the result. The result's surge,
  // sway and yaw rate are stored again; returns whether any phase was solved again (the
  // outputs are then stale).
  bool polish(const std::vector<Eigen::Vector3d>& net) {
    const std::vector<int> failing = newton_again(net);
    const bool polished =
        !failing.empty() || std::any_of(net.begin(), net.end(), [&](const Eigen::Vector3d& w) {
          return w.cwiseProduct(row_scale_).lpNorm<Eigen::Infinity>() > o_.tolerance;
        });
    result_.recoil_fallback_phases = int(failing.size());
    continue_from_neighbours(failing);
    restart_remaining(failing);
    for (int j = 0; j < m_; ++j) store(j, solutions_[std::size_t(j)]);
    return polished;
  }

  // The largest residuals the outputs pass measured (net), and the verdict when they exceed the
  // tolerance.
  void measure_residuals(const std::vector<Eigen::Vector3d>& net) {
    result_.max_force_residual = 0.0;
    result_.max_torque_residual = 0.0;
    for (const Eigen::Vector3d& w : net) {
      const Eigen::Vector3d r = w.cwiseProduct(row_scale_);
      result_.max_force_residual = std::max(result_.max_force_residual, std::hypot(r(0), r(1)));
      result_.max_torque_residual = std::max(result_.max_torque_residual, std::abs(r(2)));
    }
    if (!(std::max(result_.max_force_residual, result_.max_torque_residual) <=
          std::sqrt(2.0) * o_.tolerance)) {
      result_.termination = Termination::not_converged;
      result_.message = fmt::format(
          "recoil: net force and torque did not reach the tolerance {} at every phase (largest "
          "force residual {:.3g}, torque residual {:.3g}, relative to the broadside force; {} "
          "phases needed the fallback, {} the multi-start with {} starts)",
          o_.tolerance, result_.max_force_residual, result_.max_torque_residual,
          result_.recoil_fallback_phases, result_.recoil_multistart_phases,
          result_.recoil_multistart_starts);
    }
  }

 private:
  // Scaled residual r(z) at phase j and its Jacobian ∂r/∂z.
  Eigen::Vector3d residual(int j, const Eigen::Vector3d& z, Eigen::Matrix3d& jacobian) {
    Eigen::Matrix3d d;
    const Wrench wr = kernel_.wrench(j, z(0) * v_w_, z(1) * v_w_, z(2) * v_w_ / length_, &d);
    jacobian = row_scale_.asDiagonal() * d * column_scale_.asDiagonal();
    return Eigen::Vector3d(wr.fx, wr.fy, wr.m).cwiseProduct(row_scale_).eval();
  }

  // Phase j's residual as the solvers of phase_balance.hpp take it.
  auto phase_residual(int j) {
    return [this, j](const Eigen::Vector3d& z, Eigen::Matrix3d& jacobian) {
      return residual(j, z, jacobian);
    };
  }

  // Newton with backtracking at phase j from z (updated in place); whether it converged.
  bool newton(int j, Eigen::Vector3d& z, bool accept_small_step) {
    const BalanceSolve s =
        newton_backtracking(phase_residual(j), z, o_.tolerance, o_.max_iterations,
                            accept_small_step ? kAcceptStep : 0.0);
    result_.iterations += s.iterations;
    return s.converged;
  }

  // Phase j's surge, sway and yaw rate from its solution z.
  void store(int j, const Eigen::Vector3d& z) {
    result_.surge_m_s[std::size_t(j)] = z(0) * v_w_;
    result_.sway_m_s[std::size_t(j)] = z(1) * v_w_;
    result_.yaw_rate_rad_s[std::size_t(j)] = z(2) * v_w_ / length_;
  }

  // Newton again, every residual checked, at the phases whose residual in net exceeds the
  // tolerance; returns those where it failed.
  std::vector<int> newton_again(const std::vector<Eigen::Vector3d>& net) {
    std::vector<int> failing;
    for (int j = 0; j < m_; ++j) {
      const Eigen::Vector3d r = net[std::size_t(j)].cwiseProduct(row_scale_);
      if (r.lpNorm<Eigen::Infinity>() <= o_.tolerance) continue;
      solved_[std::size_t(j)] = newton(j, solutions_[std::size_t(j)], false) ? 1 : 0;
      if (!solved_[std::size_t(j)]) failing.push_back(j);
    }
    return failing;
  }

  // The local solve at phase j from start; on success, phase j is solved.
  bool try_start(int j, const Eigen::Vector3d& start) {
    Eigen::Vector3d z = start;
    const BalanceSolve s =
        local_balance_solve(phase_residual(j), z, o_.tolerance, o_.max_iterations);
    result_.iterations += s.iterations;
    if (s.converged) {
      solutions_[std::size_t(j)] = z;
      solved_[std::size_t(j)] = 1;
    }
    return s.converged;
  }

  // 1. Continuation from solved neighbours, forward and backward in phase, repeated while it
  //    solves more phases: the neighbour's root and its linear extrapolation.
  void continue_from_neighbours(const std::vector<int>& failing) {
    const int m = m_;
    auto wrap = [m](int j) { return ((j % m) + m) % m; };
    for (bool progress = !failing.empty(); progress;) {
      progress = false;
      for (int j : failing) {
        if (solved_[std::size_t(j)]) continue;
        for (int side : {-1, 1}) {
          const int a = wrap(j + side), b = wrap(j + 2 * side);
          if (!solved_[std::size_t(a)]) continue;
          const Eigen::Vector3d& za = solutions_[std::size_t(a)];
          if ((solved_[std::size_t(b)] && try_start(j, 2.0 * za - solutions_[std::size_t(b)])) ||
              try_start(j, za)) {
            progress = true;
            break;
          }
        }
      }
    }
  }

  // 2. The steady motion, then 3. a bounded multi-start around the mean of the solved phases
  //    (box half-widths from their spread), fixed seed per phase.
  void restart_remaining(const std::vector<int>& failing) {
    Eigen::Vector3d centre(result_.eta, 0.0, 0.0), spread(0.25, 0.25, 0.25);
    {
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
      Eigen::Vector3d hi = -lo, sum = Eigen::Vector3d::Zero();
      int count = 0;
      for (int j = 0; j < m_; ++j) {
        if (!solved_[std::size_t(j)]) continue;
        lo = lo.cwiseMin(solutions_[std::size_t(j)]);
        hi = hi.cwiseMax(solutions_[std::size_t(j)]);
        sum += solutions_[std::size_t(j)];
        ++count;
      }
      if (count > 0) {
        centre = sum / count;
        spread = spread.cwiseMax(0.5 * (hi - lo));
      }
    }
    for (int j : failing) {
      if (solved_[std::size_t(j)] || try_start(j, Eigen::Vector3d(result_.eta, 0.0, 0.0))) {
        continue;
      }
      const MultiStart ms =
          multi_start(phase_residual(j), solutions_[std::size_t(j)], centre, spread,
                      kMultiStartSeed + std::uint64_t(j), o_.tolerance, o_.max_iterations);
      result_.iterations += ms.solve.iterations;
      result_.recoil_multistart_starts += ms.starts;
      ++result_.recoil_multistart_phases;
      if (ms.solve.converged) solved_[std::size_t(j)] = 1;
    }
  }

  WrenchKernel& kernel_;
  const PropulsionOptions& o_;
  Propulsion& result_;
  const int m_;
  const double v_w_, length_;
  const Eigen::Vector3d column_scale_, row_scale_;
  std::vector<Eigen::Vector3d> solutions_;
  std::vector<char> solved_;
};

// Recoil, from the steady η: the forward pass, the outputs, the polish and, when it changed
// anything, the outputs again; the residuals measured from the last outputs pass.
void solve_recoil(WrenchKernel& kernel, const Sampling& g, const Body& body,
                  const PropulsionOptions& o, double broadside, Propulsion& result) {
  RecoilBalance balance(kernel, g, body, o, broadside, result);
  balance.forward_pass();
  set_mean_speed(g, body, true, result);
  std::vector<Eigen::Vector3d> net = fill_outputs(g, kernel, body, o, result);
  if (balance.polish(net)) {
    set_mean_speed(g, body, true, result);
    net = fill_outputs(g, kernel, body, o, result);
  }
  balance.measure_residuals(net);
}

// The verdict of a solve that reached the tolerance (a result without a message).
void report_converged(const RootResult& root, const Sampling& g, const PropulsionOptions& o,
                      Propulsion& result) {
  result.termination = Termination::converged;
  result.message =
      o.recoil ? fmt::format(
                     "converged: steady eta by Brent in {} iterations, then "
                     "surge, sway and yaw per phase (Newton; {} of {} phases needed the "
                     "fallback, {} of them the multi-start with {} starts)",
                     root.iterations, result.recoil_fallback_phases, g.phases,
                     result.recoil_multistart_phases, result.recoil_multistart_starts)
               : fmt::format("converged: steady eta by Brent in {} iterations", root.iterations);
}

}  // namespace

Propulsion solve_propulsion(const Medium& medium, const Body& body, const WaveSpec& wave,
                            const PropulsionOptions& o) {
  validate(medium);
  validate(body);
  validate(wave);
  validate(o);
  const Sampling g = sample_wave(body, wave, sampling_options(body, o));
  const LawCoefficients<double> c = effective_coefficients(medium);
  WrenchKernel kernel(g, medium.law, c, head_effect(body));  // effects, chosen once
  Propulsion result = wave_scales(g, body);
  const double broadside = broadside_force(medium, c, g);
  const RootResult root = solve_steady(kernel, g, o, broadside);
  result.iterations = root.iterations;
  if (!root.found) {
    report_no_root(root, o, result);
    result.force_evaluations = kernel.evaluations();
    return result;
  }
  result.eta = root.x;
  result.v_x_m_s = root.x * g.wave_speed_m_s;
  if (o.recoil) {
    solve_recoil(kernel, g, body, o, broadside, result);
  } else {
    result.max_force_residual = std::abs(root.f);
    set_mean_speed(g, body, false, result);
    fill_outputs(g, kernel, body, o, result);
  }
  if (result.message.empty()) report_converged(root, g, o, result);
  result.force_evaluations = kernel.evaluations();
  return result;
}

}  // namespace scincus::rft
