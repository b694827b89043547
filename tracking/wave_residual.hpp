#pragma once
// The wave fit's Ceres cost function (internal to tracking/, exposed for its derivative test).
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <ceres/ceres.h>

#include "core/thread_scratch.hpp"
#include "core/units.hpp"

namespace scincus::tracking {

// The residuals of one frame: for each marker present, the model's phase
// u = 2π (X/λ + f t) + φ and the misfit r = A sin u + c_t − Y, with the analytic Jacobian.
// Parameter blocks: {A, λ, f, φ} and, with per-frame offsets, {c_t}.
//
// The robust loss ρ acts on each marker's residual separately (one outlying marker must not
// down-weight its whole frame), so it is applied here rather than by Ceres per block: the
// residual is replaced by r̃ = sign(r) √ρ(r²), whose squares sum to Ceres's robust cost
// ½ Σ ρ(r²), with dr̃/dθ = ρ'(r²) r / r̃ · dr/dθ. The loss itself is a ceres::LossFunction.
// One block per frame instead of one per observation keeps Ceres's per-block overhead off the
// 10 × 500 observations.
class FrameWaveResidual final : public ceres::CostFunction {
 public:
  FrameWaveResidual(double t, std::vector<double> X, std::vector<double> Y, bool with_offset,
                    const ceres::LossFunction* loss)
      : t_(t), X_(std::move(X)), Y_(std::move(Y)), with_offset_(with_offset), loss_(loss) {
    set_num_residuals(int(X_.size()));
    mutable_parameter_block_sizes()->push_back(4);
    if (with_offset_) mutable_parameter_block_sizes()->push_back(1);
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* p = parameters[0];
    const double A = p[0], lambda = p[1], f = p[2], phi = p[3];
    const double offset = with_offset_ ? parameters[1][0] : 0.0;
    const double phase_t = core::kTwoPi * f * t_ + phi;
    const double dX = -core::kTwoPi / (lambda * lambda);
    for (std::size_t i = 0; i < X_.size(); ++i) {
      const double u = core::kTwoPi * X_[i] / lambda + phase_t;
      const double s = std::sin(u), c = std::cos(u);
      const double r = A * s + offset - Y_[i];
      double scale = 1.0;  // dr̃/dr
      double robust = r;
      if (loss_) {
        double rho[3];
        loss_->Evaluate(r * r, rho);
        robust = std::copysign(std::sqrt(rho[0]), r);
        scale = std::abs(robust) > 1e-300 ? rho[1] * r / robust : std::sqrt(rho[1]);
      }
      residuals[i] = robust;
      if (!jacobians) continue;
      if (jacobians[0]) {
        double* J = jacobians[0] + 4 * i;
        J[0] = scale * s;
        J[1] = scale * A * c * X_[i] * dX;
        J[2] = scale * A * c * core::kTwoPi * t_;
        J[3] = scale * A * c;
      }
      if (with_offset_ && jacobians[1]) jacobians[1][i] = scale;
    }
    return true;
  }

 private:
  double t_;
  std::vector<double> X_, Y_;
  bool with_offset_;
  const ceres::LossFunction* loss_;
};

// The same frame with its lateral offset c_t eliminated (variable projection): for the current
// wave parameters, c_t is the exact minimizer of the frame's robust cost ½ Σ ρ(r_i²) (the mean
// without a loss; iteratively reweighted from the median with one), so the fit has 4 parameters
// instead of 4 + frames. Its Jacobian is the total derivative: dr_i/dθ = ∂r_i/∂θ + dc_t/dθ with
// dc_t/dθ = −Σ ω_j ∂r_j/∂θ / Σ ω_j, ω = ρ' + 2 ρ'' r² (from differentiating Σ ρ'(r²) r = 0).
// At the optimum this gives the same solution as fitting c_t jointly, and JᵀJ equals the Schur
// complement of the joint JᵀJ in the wave parameters (the covariance with c_t marginalized).
class ProjectedFrameWaveResidual final : public ceres::CostFunction {
 public:
  ProjectedFrameWaveResidual(double t, std::vector<double> X, std::vector<double> Y,
                             const ceres::LossFunction* loss)
      : t_(t), X_(std::move(X)), Y_(std::move(Y)), loss_(loss) {
    set_num_residuals(int(X_.size()));
    mutable_parameter_block_sizes()->push_back(4);
  }

  // The eliminated offset at these wave parameters.
  double offset(const double* p) const {
    std::vector<double> r0(X_.size());
    for (std::size_t i = 0; i < X_.size(); ++i) r0[i] = p[0] * std::sin(phase(p, i)) - Y_[i];
    return best_offset(r0, scratch());
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* p = parameters[0];
    const double A = p[0], lambda = p[1];
    const double dX = -core::kTwoPi / (lambda * lambda);
    const std::size_t n = X_.size();
    Scratch& work = scratch();
    std::vector<double>&r0 = work.r0, &J = work.J, &scale = work.scale;
    r0.resize(n);
    J.resize(jacobians && jacobians[0] ? 4 * n : 0);
    scale.assign(n, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
      const double u = phase(p, i);
      const double s = std::sin(u), c = std::cos(u);
      r0[i] = A * s - Y_[i];
      if (J.empty()) continue;
      J[4 * i + 0] = s;
      J[4 * i + 1] = A * c * X_[i] * dX;
      J[4 * i + 2] = A * c * core::kTwoPi * t_;
      J[4 * i + 3] = A * c;
    }
    std::vector<double>& rho_at_offset = work.rho_at_offset;
    const double offset_value = best_offset(r0, work, &rho_at_offset);
    const bool have_rho = !rho_at_offset.empty();
    double mean_J[4] = {0, 0, 0, 0}, omega_sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = r0[i] + offset_value;
      double robust = r, omega = 1.0;
      if (loss_) {
        double rho_here[3];
        const double* rho = rho_here;
        if (have_rho) {
          rho = rho_at_offset.data() + 3 * i;
        } else {
          loss_->Evaluate(r * r, rho_here);
        }
        robust = std::copysign(std::sqrt(rho[0]), r);
        scale[i] = std::abs(robust) > 1e-300 ? rho[1] * r / robust : std::sqrt(rho[1]);
        omega = rho[1] + 2.0 * rho[2] * r * r;
      }
      residuals[i] = robust;
      if (J.empty()) continue;
      omega_sum += omega;
      for (int k = 0; k < 4; ++k) mean_J[k] += omega * J[4 * i + std::size_t(k)];
    }
    if (J.empty()) return true;
    if (omega_sum > 1e-300) {
      for (double& m : mean_J) m /= omega_sum;
    } else {
      std::fill(mean_J, mean_J + 4, 0.0);  // every residual outlying: c_t locally flat
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 4; ++k) {
        jacobians[0][4 * i + std::size_t(k)] = scale[i] * (J[4 * i + std::size_t(k)] - mean_J[k]);
      }
    }
    return true;
  }

 private:
  // Scratch of Evaluate and best_offset, one set per thread (Ceres evaluates the 500 frames many
  // times per solve, possibly from several threads; core/thread_scratch.hpp).
  struct Scratch {
    std::vector<double> r0, J, scale, rho_at_offset, rho_mean, sorted;
  };
  static Scratch& scratch() { return core::thread_scratch<Scratch>(); }
  double phase(const double* p, std::size_t i) const {
    return core::kTwoPi * (X_[i] / p[1] + p[2] * t_) + p[3];
  }
  // argmin_c Σ ρ((r0_i + c)²): the mean without a loss; with one, Newton steps on
  // g(c) = Σ ρ'(r²) r from the median (exact after a few steps for Huber's piecewise quadratic),
  // falling back to a reweighting step where the curvature Σ ω is not positive (Cauchy's tails).
  // Fast path first: when every residual about the mean lies where ρ' = 1 and ρ'' = 0 (all
  // inlying for Huber, the usual case near the solution), the mean is a stationary point of the
  // convex cost and so its minimizer; rho_at_c (if given) then holds ρ at every r0_i + c, so the
  // caller need not evaluate the loss again, and is left empty otherwise.
  double best_offset(const std::vector<double>& r0, Scratch& work,
                     std::vector<double>* rho_at_c = nullptr) const {
    if (rho_at_c) rho_at_c->clear();
    if (r0.empty()) return 0.0;
    double c = 0.0;
    for (double r : r0) c -= r;
    c /= double(r0.size());
    if (!loss_) return c;
    {
      std::vector<double>& rho_mean = work.rho_mean;
      rho_mean.resize(3 * r0.size());
      bool quadratic = true;
      for (std::size_t i = 0; i < r0.size() && quadratic; ++i) {
        const double e = r0[i] + c;
        double* rho = rho_mean.data() + 3 * i;
        loss_->Evaluate(e * e, rho);
        quadratic = rho[1] == 1.0 && rho[2] == 0.0;
      }
      if (quadratic) {
        if (rho_at_c) rho_at_c->swap(rho_mean);
        return c;
      }
    }
    std::vector<double>& sorted = work.sorted;
    sorted.assign(r0.begin(), r0.end());
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2),
                     sorted.end());
    c = -sorted[sorted.size() / 2];
    double spread = 0.0;
    for (double r : r0) spread = std::max(spread, std::abs(r + c));
    for (int it = 0; it < 50; ++it) {
      double gradient = 0.0, curvature = 0.0, weights = 0.0, weighted = 0.0;
      for (double r : r0) {
        const double e = r + c;
        double rho[3];
        loss_->Evaluate(e * e, rho);
        gradient += rho[1] * e;
        curvature += rho[1] + 2.0 * rho[2] * e * e;
        weights += rho[1];
        weighted += rho[1] * r;
      }
      double next = c;
      if (curvature > 1e-12 * weights && curvature > 0.0) {
        next = c - gradient / curvature;
      } else if (weights > 0.0) {
        next = -weighted / weights;
      }
      const bool done = std::abs(next - c) <= 1e-14 * (spread + std::abs(c)) + 1e-300;
      c = next;
      if (done) break;
    }
    return c;
  }

  double t_;
  std::vector<double> X_, Y_;
  const ceres::LossFunction* loss_;
};

}  // namespace scincus::tracking
