#pragma once
// The wave fit's Ceres cost function (internal to tracking/, exposed for its derivative test).
#include <cmath>
#include <utility>
#include <vector>

#include <ceres/ceres.h>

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

}  // namespace scincus::tracking
