#pragma once
// The contact kernel variants: one function template over the declared contact model, chosen once
// at set-up (no per-contact branch on the model). Used for grain–grain, grain–wall and grain–body
// contacts alike.
#include <type_traits>

#include "dem/contact.hpp"
#include "dem/scene.hpp"

namespace scincus::dem {

struct HertzLaw {};
struct LinearLaw {};
struct NoFriction {};
struct CoulombFriction {};
struct CundallHistory {};

// Force on grain i of a contact with normal n (unit, from i towards the other body), overlap
// delta > 0 and v_rel, the velocity of the other body relative to i at the contact point.
// inv_mass_sum = 1/m_i (+ 1/m_j for a grain pair) sets the Coulomb one-step stop gain; xi is the
// Cundall history (CundallHistory only). Returns the normal force magnitude; n_cross_ft receives
// n × F_t (the torque on a sphere of radius r at the contact is r · n × F_t).
template <class Normal, class Tangential, bool kRotation>
inline double contact_force(Vec3 n, double delta, Vec3 v_rel, const PairCoefficients& c,
                            double inv_mass_sum, double dt, double kt_ratio, Vec3* xi, Vec3& f_i,
                            Vec3& n_cross_ft) {
  const double v_n = dot(v_rel, n);
  double f_n = 0.0;
  double stiffness = 0.0;
  if constexpr (std::is_same_v<Normal, HertzLaw>) {
    const double s = root(delta);
    f_n = hertz_normal(delta, s, v_n, c.k, c.g_n);
    stiffness = hertz_stiffness(s, c.k);
  } else {
    f_n = linear_normal(delta, v_n, c.k, c.g_n);
    stiffness = c.k;
  }
  f_i = (-f_n) * n;
  if constexpr (!std::is_same_v<Tangential, NoFriction>) {
    const Vec3 slip = v_n * n - v_rel;  // velocity of i relative to the other body, tangential
    Vec3 ft;
    if constexpr (std::is_same_v<Tangential, CoulombFriction>) {
      // Effective tangential mass: with rotation a solid sphere's contact point also turns
      // (r²/I = 5/(2m)), so 1/m_t = 7/2 Σ 1/m; half of the one-step stop gain keeps several
      // simultaneous contacts from overshooting.
      const double inv_m_t = inv_mass_sum * (kRotation ? 3.5 : 1.0);
      ft = coulomb_tangential(slip, f_n, c.mu, 0.5 / (inv_m_t * dt));
    } else {
      ft = cundall_tangential(*xi, n, slip, dt, f_n, c.mu, kt_ratio * stiffness);
    }
    f_i = f_i + ft;
    if constexpr (kRotation) n_cross_ft = cross(n, ft);
  }
  (void)stiffness;
  (void)kt_ratio;
  (void)xi;
  return f_n;
}

// Calls f.template operator()<Normal, Tangential, kRotation>() for the declared model: the one
// place a run-time model becomes a compile-time variant.
template <class F>
void dispatch_contact_model(NormalModel normal, TangentialModel tangential, bool rotation, F&& f) {
  auto with_rotation = [&]<class N, class T>() {
    if (rotation) {
      f.template operator()<N, T, true>();
    } else {
      f.template operator()<N, T, false>();
    }
  };
  auto with_tangential = [&]<class N>() {
    switch (tangential) {
      case TangentialModel::none:
        with_rotation.template operator()<N, NoFriction>();
        break;
      case TangentialModel::coulomb:
        with_rotation.template operator()<N, CoulombFriction>();
        break;
      case TangentialModel::cundall:
        with_rotation.template operator()<N, CundallHistory>();
        break;
    }
  };
  if (normal == NormalModel::hertz) {
    with_tangential.template operator()<HertzLaw>();
  } else {
    with_tangential.template operator()<LinearLaw>();
  }
}

}  // namespace scincus::dem
