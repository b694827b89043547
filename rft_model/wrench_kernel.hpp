#pragma once
// The solve's inner loop: the net force and torque (about the phase's centroid) of the medium on
// the sampled body at one phase, for a rigid motion (surge v_x, sway v_y, yaw rate ω) added to the
// wave's body-frame velocity — and, in the same pass, its exact Jacobian with respect to
// (v_x, v_y, ω) from the force law's analytic derivatives (force_law.hpp), for Newton.
// The node loop runs over whole arrays (Eigen array expressions: SIMD sqrt and division), the law
// chosen once per call, not per node.
#include <optional>

#include <Eigen/Core>

#include "rft_model/effects.hpp"
#include "rft_model/force_law.hpp"
#include "rft_model/sampling.hpp"

namespace scincus::rft {

// Granular laws depend on the direction of the velocity only, so an element's force jumps as its
// velocity passes through zero (at rest it may take any value of the law's forces: set-valued,
// like Coulomb friction). A continuous body integrates that jump smoothly; a quadrature node does
// not, and the per-phase recoil balance then has no exact root whenever the balanced motion puts
// a node near rest (a wave crest at small η: the DEM medium at A/λ ≲ 0.25). The kernel therefore
// ramps every granular element's (and the head plate's) force linearly to zero below the rest
// speed u_rest = kRestSpeedOverWaveSpeed · v_w: exact at |u| ≥ u_rest, continuous, zero at rest.
// A numerical regularization, not part of the law: it changes the force on a body length of
// order u_rest / |∂u/∂s| ≈ 1e-5 λ (docs/rft_model.md: effect on η measured < 1e-6).
inline constexpr double kRestSpeedOverWaveSpeed = 1e-4;

struct Wrench {
  double fx = 0.0, fy = 0.0, m = 0.0;  // N, N, N·m
};

class WrenchKernel {
 public:
  WrenchKernel(const Sampling& sampling, ForceLaw law, const LawCoefficients<double>& coefficients,
               const std::optional<HeadDrag>& head);

  // Net wrench at phase j; with `jacobian`, also ∂(F_x, F_y, M)/∂(v_x, v_y, ω) (rows, columns).
  Wrench wrench(int j, double vx, double vy, double w, Eigen::Matrix3d* jacobian = nullptr);

  // Per-node forces (N) and velocities (m/s) of the last wrench() call, body frame, and the head
  // plate's force.
  const Eigen::ArrayXd& node_fx() const { return fx_; }
  const Eigen::ArrayXd& node_fy() const { return fy_; }
  const Eigen::ArrayXd& node_ux() const { return ux_; }
  const Eigen::ArrayXd& node_uy() const { return uy_; }
  Eigen::Vector2d head_force() const { return head_force_; }
  // Power delivered to the medium by the last wrench() call, W (≥ 0 for resistive laws).
  double power() const;
  int evaluations() const { return evaluations_; }

 private:
  template <ForceLaw kLaw>
  void node_forces(int j, double vx, double vy, double w, bool jacobian);

  const Sampling& g_;
  ForceLaw law_;
  LawCoefficients<double> c_;
  std::optional<HeadDrag> head_;
  Eigen::Map<const Eigen::ArrayXd> area_;
  double inv_rest_speed_;  // 1 / u_rest
  // Scratch per node, allocated once (inv_s_, inv_q_ hold 1/s³, 1/q^{3/2} in the Jacobian pass).
  Eigen::ArrayXd ux_, uy_, ut_, un_, s2_, moving_, inv_s_, inv_q_, ft_, fn_, jtt_, jtn_, jnt_, jnn_;
  Eigen::ArrayXd a00_, a01_, a10_, a11_, fx_, fy_, kxx_, kxy_, kyx_, kyy_, kx_w_, ky_w_, ramp_;
  Eigen::Vector2d head_force_ = Eigen::Vector2d::Zero(), head_velocity_ = Eigen::Vector2d::Zero();
  int evaluations_ = 0;
};

}  // namespace scincus::rft
