#include "rft_model/wrench_kernel.hpp"

#include <ceres/jet.h>

namespace scincus::rft {
namespace {

using Array = Eigen::ArrayXd;
using Map = Eigen::Map<const Eigen::ArrayXd>;

}  // namespace

WrenchKernel::WrenchKernel(const Sampling& sampling, ForceLaw law,
                           const LawCoefficients<double>& coefficients,
                           const std::optional<HeadDrag>& head)
    : g_(sampling),
      law_(law),
      c_(coefficients),
      head_(head),
      area_(sampling.area.data(), sampling.nodes),
      inv_rest_speed_(1.0 / (kRestSpeedOverWaveSpeed * sampling.wave_speed_m_s)) {
  for (Array* a : {&ux_, &uy_,  &ut_,  &un_,  &s2_,  &moving_, &inv_s_, &inv_q_, &ft_,
                   &fn_, &jtt_, &jtn_, &jnt_, &jnn_, &a00_,    &a01_,   &a10_,   &a11_,
                   &fx_, &fy_,  &kxx_, &kxy_, &kyx_, &kyy_,    &kx_w_,  &ky_w_,  &ramp_}) {
    a->resize(g_.nodes);
  }
}

// Element forces per node, body frame, and with `jacobian` K = ∂F/∂u (2 × 2 per node, global axes,
// times the node area). The law in the element frame (force_law.hpp) and its derivatives, with
// s = |u|, q = u_t² + (1 + γ²) u_n², a = |u_n|:
//   f_n = −C_S γ u_n/√q [− C_F u_n/s]    ∂f_n/∂u_t = C_S γ u_n u_t/q^{3/2} [+ C_F u_n u_t/s³]
//                                        ∂f_n/∂u_n = −C_S γ u_t²/q^{3/2}  [− C_F u_t²/s³]
//   f_t = −C_F u_t/s − C_L u_t|u_t|/(s(s + a))   (= −C_F u_t/s − C_L sgn(u_t)(1 − a/s))
//                                        ∂f_t/∂u_t = −C_F u_n²/s³ − C_L a|u_t|/s³
//                                        ∂f_t/∂u_n = C_F u_t u_n/s³ + C_L u_t|u_t| sgn(u_n)/s³
// A zero velocity gives zero force and zero derivative (the law is not differentiable there; the
// solver never needs it, since a swimming body has no node at rest).
template <ForceLaw kLaw>
void WrenchKernel::node_forces(int j, double vx, double vy, double w, bool jacobian) {
  const std::size_t base = std::size_t(j) * std::size_t(g_.nodes);
  const Map dx(g_.dx.data() + base, g_.nodes), dy(g_.dy.data() + base, g_.nodes);
  const Map wvx(g_.vx.data() + base, g_.nodes), wvy(g_.vy.data() + base, g_.nodes);
  const Map c(g_.c.data() + base, g_.nodes), sn(g_.sn.data() + base, g_.nodes);
  ux_ = wvx + (vx - w * dy);
  uy_ = wvy + (vy + w * dx);
  ut_ = ux_ * c + uy_ * sn;
  un_ = uy_ * c - ux_ * sn;
  if constexpr (kLaw == ForceLaw::low_reynolds) {
    ft_ = -c_.c_par * ut_;
    fn_ = -c_.c_perp * un_;
    if (jacobian) {
      jtt_.setConstant(-c_.c_par);
      jnn_.setConstant(-c_.c_perp);
      jtn_.setZero();
      jnt_.setZero();
    }
  } else {
    const double g2 = c_.gamma * c_.gamma;
    s2_ = ut_.square() + un_.square();
    moving_ = (s2_ > 0.0).cast<double>();
    s2_ = (s2_ > 0.0).select(s2_, 1.0);
    inv_s_ = s2_.rsqrt();
    inv_q_ = (s2_ + g2 * un_.square()).rsqrt();
    // Rest ramp (see the header): ramp_ = min(1, |u| / u_rest), 0 at rest; skipped (exactly 1)
    // in the usual case that no node is that slow.
    const bool ramped = (moving_ * s2_).minCoeff() * inv_rest_speed_ * inv_rest_speed_ < 1.0;
    if (ramped) ramp_ = (moving_ * s2_ * inv_s_ * inv_rest_speed_).min(1.0);
    // u_t|u_t|/(s(s + |u_n|)) = sgn(u_t)(1 − |u_n|/s): no division (its rounding near u_t = 0
    // is absolute, ≈ 1e-16 C_L)
    ft_ = moving_ * (-c_.c_f * ut_ * inv_s_ - c_.c_l * ut_.sign() * (1.0 - un_.abs() * inv_s_));
    if constexpr (kLaw == ForceLaw::friction) {
      fn_ = moving_ * (-c_.c_s * c_.gamma * un_ * inv_q_ - c_.c_f * un_ * inv_s_);
    } else {
      fn_ = moving_ * (-c_.c_s * c_.gamma * un_ * inv_q_);
    }
    if (jacobian) {
      // ∇ramp = u / (|u| u_rest) inside the ramp (ramp_ < 1), 0 outside; inv_s_ is still 1/s.
      if (ramped) s2_ = (ramp_ < 1.0).cast<double>() * inv_s_ * inv_rest_speed_;  // |∇ramp|/|u|
      inv_s_ = moving_ * inv_s_.cube();  // from here on: 1/s³ and 1/q^{3/2}
      inv_q_ = moving_ * inv_q_.cube();
      if constexpr (kLaw == ForceLaw::friction) {
        jnt_ = ut_ * un_ * (c_.c_s * c_.gamma * inv_q_ + c_.c_f * inv_s_);
        jnn_ = -ut_.square() * (c_.c_s * c_.gamma * inv_q_ + c_.c_f * inv_s_);
      } else {
        jnt_ = (c_.c_s * c_.gamma) * ut_ * un_ * inv_q_;
        jnn_ = (-c_.c_s * c_.gamma) * ut_.square() * inv_q_;
      }
      jtt_ = (-c_.c_f * un_.square() - c_.c_l * un_.abs() * ut_.abs()) * inv_s_;
      jtn_ = (c_.c_f * ut_ * un_ + c_.c_l * ut_ * ut_.abs() * un_.sign()) * inv_s_;
      if (ramped) {  // ∂(ramp f)/∂u = ramp J + f ⊗ ∇ramp
        jtt_ = ramp_ * jtt_ + ft_ * ut_ * s2_;
        jtn_ = ramp_ * jtn_ + ft_ * un_ * s2_;
        jnt_ = ramp_ * jnt_ + fn_ * ut_ * s2_;
        jnn_ = ramp_ * jnn_ + fn_ * un_ * s2_;
      }
    }
    if (ramped) {
      ft_ *= ramp_;
      fn_ *= ramp_;
    }
  }
  // F = area · R f, R = [t̂ n̂] = [[c, −sn], [sn, c]]; K = area · R J Rᵀ.
  fx_ = area_ * (ft_ * c - fn_ * sn);
  fy_ = area_ * (ft_ * sn + fn_ * c);
  if (jacobian) {
    a00_ = jtt_ * c - jtn_ * sn;  // A = J Rᵀ
    a01_ = jtt_ * sn + jtn_ * c;
    a10_ = jnt_ * c - jnn_ * sn;
    a11_ = jnt_ * sn + jnn_ * c;
    kxx_ = area_ * (c * a00_ - sn * a10_);
    kxy_ = area_ * (c * a01_ - sn * a11_);
    kyx_ = area_ * (sn * a00_ + c * a10_);
    kyy_ = area_ * (sn * a01_ + c * a11_);
  }
}

Wrench WrenchKernel::wrench(int j, double vx, double vy, double w, Eigen::Matrix3d* jacobian) {
  ++evaluations_;
  const bool with_jacobian = jacobian != nullptr;
  switch (law_) {
    case ForceLaw::seed:
      node_forces<ForceLaw::seed>(j, vx, vy, w, with_jacobian);
      break;
    case ForceLaw::friction:
      node_forces<ForceLaw::friction>(j, vx, vy, w, with_jacobian);
      break;
    case ForceLaw::low_reynolds:
      node_forces<ForceLaw::low_reynolds>(j, vx, vy, w, with_jacobian);
      break;
  }
  const std::size_t base = std::size_t(j) * std::size_t(g_.nodes);
  const Map dx(g_.dx.data() + base, g_.nodes), dy(g_.dy.data() + base, g_.nodes);
  Wrench total;
  total.fx = fx_.sum();
  total.fy = fy_.sum();
  total.m = (dx * fy_ - dy * fx_).sum();
  if (jacobian) {
    // ∂u/∂(v_x, v_y, ω) = [[1, 0, −dy], [0, 1, dx]] per node.
    Eigen::Matrix3d& d = *jacobian;
    kx_w_ = kxy_ * dx - kxx_ * dy;
    ky_w_ = kyy_ * dx - kyx_ * dy;
    d(0, 0) = kxx_.sum();
    d(0, 1) = kxy_.sum();
    d(0, 2) = kx_w_.sum();
    d(1, 0) = kyx_.sum();
    d(1, 1) = kyy_.sum();
    d(1, 2) = ky_w_.sum();
    d(2, 0) = (dx * kyx_ - dy * kxx_).sum();
    d(2, 1) = (dx * kyy_ - dy * kxy_).sum();
    d(2, 2) = (dx * ky_w_ - dy * kx_w_).sum();
  }
  head_force_.setZero();
  head_velocity_.setZero();
  if (head_) {
    // One plate: differentiated by forward-mode Jets (its cost is one node's).
    using Jet = ceres::Jet<double, 3>;
    const BodyPoint& h = g_.head[std::size_t(j)];
    const Jet jvx(vx, 0), jvy(vy, 1), jw(w, 2);
    const Jet ux = h.vx + jvx - jw * h.y;
    const Jet uy = h.vy + jvy + jw * h.x;
    const Jet u_t = ux * h.c + uy * h.sn;
    const Jet u_n = uy * h.c - ux * h.sn;
    const LawCoefficients<Jet> cj{Jet(c_.c_s),   Jet(c_.c_f),    Jet(c_.c_l),
                                  Jet(c_.gamma), Jet(c_.c_perp), Jet(c_.c_par)};
    Eigen::Matrix<Jet, 2, 1> f = head_->force(law_, cj, u_t, u_n, h.c, h.sn);
    if (law_ != ForceLaw::low_reynolds) {  // the rest ramp, as for the elements
      const Jet speed2 = ux * ux + uy * uy;
      if (speed2.a > 0.0 && speed2.a * inv_rest_speed_ * inv_rest_speed_ < 1.0) {
        f *= sqrt(speed2) * inv_rest_speed_;
      }
    }
    const Jet m = h.x * f(1) - h.y * f(0);
    total.fx += f(0).a;
    total.fy += f(1).a;
    total.m += m.a;
    head_force_ = {f(0).a, f(1).a};
    head_velocity_ = {ux.a, uy.a};
    if (jacobian) {
      jacobian->row(0) += f(0).v.transpose();
      jacobian->row(1) += f(1).v.transpose();
      jacobian->row(2) += m.v.transpose();
    }
  }
  return total;
}

double WrenchKernel::power() const {
  return -(fx_ * ux_ + fy_ * uy_).sum() - head_force_.dot(head_velocity_);
}

}  // namespace scincus::rft
