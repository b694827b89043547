#pragma once
// Globalized solves of one phase's recoil balance r(z) = 0, three unknowns z (scaled surge, sway,
// yaw rate) and three equations (scaled net force and torque). `residual(z, jacobian)` returns r
// and fills ∂r/∂z.
//
// Why more than Newton: the granular laws depend on the direction of the velocity only, so r
// saturates at large |z| and ½‖r‖² has flat regions and non-zero local minima where the Jacobian
// is nearly singular. With C_L = 0 (the DEM medium) Newton continued from the previous phases
// stalls there at some phases although a root exists. The fallbacks, cheapest first:
//   newton_backtracking   Newton step, halved until ‖r‖ decreases (Armijo on ‖r‖)
//   levenberg_marquardt   (JᵀJ + μ diag JᵀJ) δ = −Jᵀr with Nielsen's damping update: a descent
//                         method on ½‖r‖² that does not need a regular Jacobian
//   multi_start           both of them from deterministic pseudo-random starts (fixed seed) in
//                         boxes of growing size around a centre; the first root found wins
#include <algorithm>
#include <cmath>
#include <cstdint>

#include <Eigen/Dense>

namespace scincus::rft {

struct BalanceSolve {
  bool converged = false;
  int iterations = 0;
  int evaluations = 0;  // residual (with Jacobian) evaluations
};

// Newton with backtracking on ‖r‖ from z (updated in place to the last accepted iterate).
// accept_step > 0: a full step at most that long (max norm) is taken without evaluating its
// residual and reported converged (the caller then measures the residual itself).
template <class Residual>
BalanceSolve newton_backtracking(Residual&& residual, Eigen::Vector3d& z, double tolerance,
                                 int max_iterations, double accept_step = 0.0) {
  BalanceSolve s;
  Eigen::Matrix3d jacobian, trial_jacobian;
  Eigen::Vector3d r = residual(z, jacobian);
  ++s.evaluations;
  for (; s.iterations < max_iterations; ++s.iterations) {
    if (r.lpNorm<Eigen::Infinity>() <= tolerance) {
      s.converged = true;
      return s;
    }
    const Eigen::Vector3d step = jacobian.fullPivLu().solve(-r);
    if (!step.allFinite()) return s;
    if (accept_step > 0.0 && step.lpNorm<Eigen::Infinity>() <= accept_step) {
      z += step;
      ++s.iterations;
      s.converged = true;
      return s;
    }
    double alpha = 1.0;
    Eigen::Vector3d trial = z + step, r_trial = residual(trial, trial_jacobian);
    ++s.evaluations;
    int halving = 0;
    for (; halving < 30 && !(r_trial.norm() <= (1.0 - 1e-4 * alpha) * r.norm()); ++halving) {
      alpha *= 0.5;
      trial = z + alpha * step;
      r_trial = residual(trial, trial_jacobian);
      ++s.evaluations;
    }
    if (halving == 30) return s;  // no descent along the Newton direction: stalled
    z = trial;
    r = r_trial;
    jacobian = trial_jacobian;
  }
  s.converged = r.lpNorm<Eigen::Infinity>() <= tolerance;
  return s;
}

// Levenberg–Marquardt on ½‖r‖² from z (updated in place to the best iterate). Madsen, Nielsen &
// Tingleff, "Methods for non-linear least squares problems" (2004), algorithm 3.16.
template <class Residual>
BalanceSolve levenberg_marquardt(Residual&& residual, Eigen::Vector3d& z, double tolerance,
                                 int max_iterations) {
  BalanceSolve s;
  Eigen::Matrix3d jacobian, trial_jacobian;
  Eigen::Vector3d r = residual(z, jacobian);
  ++s.evaluations;
  Eigen::Matrix3d a = jacobian.transpose() * jacobian;
  Eigen::Vector3d g = jacobian.transpose() * r;
  double mu = 1e-3 * std::max(a.diagonal().maxCoeff(), 1e-300), nu = 2.0;
  for (; s.iterations < max_iterations; ++s.iterations) {
    if (r.lpNorm<Eigen::Infinity>() <= tolerance) {
      s.converged = true;
      return s;
    }
    if (!(g.lpNorm<Eigen::Infinity>() > 1e-300)) return s;  // stationary point of ½‖r‖²
    Eigen::Matrix3d damped = a;
    // Marquardt's scaling by diag(JᵀJ), floored so a column the residual is flat in still damps.
    const double floor = 1e-12 * std::max(a.diagonal().maxCoeff(), 1e-300);
    for (int k = 0; k < 3; ++k) damped(k, k) += mu * std::max(a(k, k), floor);
    const Eigen::Vector3d step = damped.ldlt().solve(-g);
    if (!step.allFinite()) return s;
    if (step.norm() <= 1e-15 * (z.norm() + 1e-15)) return s;  // no progress possible
    const Eigen::Vector3d trial = z + step;
    const Eigen::Vector3d r_trial = residual(trial, trial_jacobian);
    ++s.evaluations;
    // Gain ratio: actual over predicted decrease of ½‖r‖² (predicted ½ δᵀ(μ D δ − g)).
    Eigen::Vector3d d_step = step;
    for (int k = 0; k < 3; ++k) d_step(k) *= mu * std::max(a(k, k), floor);
    const double predicted = 0.5 * step.dot(d_step - g);
    const double actual = 0.5 * (r.squaredNorm() - r_trial.squaredNorm());
    const double rho = predicted > 0.0 ? actual / predicted : -1.0;
    if (rho > 0.0 && r_trial.allFinite()) {
      z = trial;
      r = r_trial;
      jacobian = trial_jacobian;
      a = jacobian.transpose() * jacobian;
      g = jacobian.transpose() * r;
      mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      nu = 2.0;
    } else {
      mu *= nu;
      nu *= 2.0;
      if (!(mu < 1e30)) return s;
    }
  }
  s.converged = r.lpNorm<Eigen::Infinity>() <= tolerance;
  return s;
}

// Newton from z, then Levenberg–Marquardt from the same start if Newton stalls; z becomes the
// root when one is found and is left unchanged otherwise.
template <class Residual>
BalanceSolve local_balance_solve(Residual&& residual, Eigen::Vector3d& z, double tolerance,
                                 int max_iterations) {
  Eigen::Vector3d trial = z;
  BalanceSolve s = newton_backtracking(residual, trial, tolerance, max_iterations);
  if (!s.converged) {
    trial = z;
    const BalanceSolve lm = levenberg_marquardt(residual, trial, tolerance, 2 * max_iterations);
    s.converged = lm.converged;
    s.iterations += lm.iterations;
    s.evaluations += lm.evaluations;
  }
  if (s.converged) z = trial;
  return s;
}

// Deterministic uniform numbers in [−1, 1) (splitmix64): the same starts on every machine and
// standard library, unlike std::uniform_real_distribution.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  double symmetric() {
    std::uint64_t x = (state_ += 0x9E3779B97F4A7C15ull);
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    x ^= x >> 31;
    return double(x >> 11) * 0x1.0p-52 - 1.0;
  }

 private:
  std::uint64_t state_;
};

struct MultiStart {
  BalanceSolve solve;
  int starts = 0;  // starts tried (the last one converged when solve.converged)
};

// Bounded multi-start: local_balance_solve from `starts_per_box` points in each of the boxes
// centre ± half_width · 2^k, k = 0 … boxes − 1, seeded by `seed`. z becomes the first root found.
template <class Residual>
MultiStart multi_start(Residual&& residual, Eigen::Vector3d& z, const Eigen::Vector3d& centre,
                       const Eigen::Vector3d& half_width, std::uint64_t seed, double tolerance,
                       int max_iterations, int boxes = 4, int starts_per_box = 8) {
  MultiStart m;
  SplitMix64 random(seed);
  for (int box = 0; box < boxes; ++box) {
    const double size = std::ldexp(1.0, box);
    for (int k = 0; k < starts_per_box; ++k) {
      Eigen::Vector3d start;
      for (int i = 0; i < 3; ++i) start(i) = centre(i) + size * half_width(i) * random.symmetric();
      ++m.starts;
      const BalanceSolve s = local_balance_solve(residual, start, tolerance, max_iterations);
      m.solve.iterations += s.iterations;
      m.solve.evaluations += s.evaluations;
      if (s.converged) {
        m.solve.converged = true;
        z = start;
        return m;
      }
    }
  }
  return m;
}

}  // namespace scincus::rft
