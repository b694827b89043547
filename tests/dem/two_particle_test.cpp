// Two grains colliding head-on through the whole engine, against the Hertz solution and the
// reference contact ODE (tests/reference/hertz_contact.hpp).
#include <gtest/gtest.h>

#include "tests/dem/dem_test_support.hpp"
#include "tests/reference/hertz_contact.hpp"

namespace scincus::dem {
namespace {

struct Collision {
  double duration_s = 0.0, max_overlap_m = 0.0, restitution = 0.0, dt = 0.0;
};

Collision collide(double g_n, double speed, double dt_fraction) {
  Scene s = testing::glass_scene();
  s.species[0].g_n = g_n;
  s.species[0].mu = 0.0;
  const double r = 0.5 * s.species[0].diameter_m;
  Particles p;
  p.add(0.05 - r, 0.05, 0.05, r, 0, s.species[0].density_kg_m3);
  p.add(0.05 + r, 0.05, 0.05, r, 0, s.species[0].density_kg_m3);
  p.vx = {0.5 * speed, -0.5 * speed};
  s.run.expected_speed_m_s = speed;
  Engine e = testing::make_engine(s, p, 1, dt_fraction);
  Collision c;
  c.dt = e.dt();
  int in_contact = 0;
  for (int step = 0; step < 100000; ++step) {
    e.step();
    const auto& q = e.particles();
    const double gap = std::abs(q.x[1] - q.x[0]) - 2 * r;
    if (gap < 0.0) {
      ++in_contact;
      c.max_overlap_m = std::max(c.max_overlap_m, -gap);
    } else if (in_contact > 0) {
      break;
    }
  }
  const auto& q = e.particles();
  c.restitution = (q.vx[1] - q.vx[0]) / speed;  // grain 1 sits at larger x
  c.duration_s = in_contact * e.dt();
  return c;
}

double glass_m_eff() {
  const double r = 1.5e-3;
  return 0.5 * 2470.0 * 4.0 / 3.0 * 3.141592653589793 * r * r * r;
}

TEST(TwoParticle, ElasticCollisionTimeAndOverlapWithinOnePercentOfHertz) {
  // Analytic Hertz solution (dem/contact.hpp): t_c and δ_max. dt = t_c/1000, so the step count
  // resolves t_c to 0.1 % and the sampled maximum to (π/1000)² relative.
  for (double v : {0.01, 0.1, 1.0}) {
    const Collision c = collide(0.0, v, 0.001);
    EXPECT_NEAR(c.duration_s / hertz_collision_time(glass_m_eff(), 2e6, v), 1.0, 0.01) << v;
    EXPECT_NEAR(c.max_overlap_m / hertz_max_overlap(glass_m_eff(), 2e6, v), 1.0, 0.01) << v;
    EXPECT_NEAR(c.restitution, 1.0, 1e-3) << v;
  }
}

TEST(TwoParticle, RestitutionFollowsTheContactOdeAndFallsWithSpeed) {
  // Reference: RK4 of the damped contact ODE. At the default dt = t_c/20 velocity Verlet is
  // second order in dt: 1 % is the stated tolerance at the default step.
  double last = 2.0;
  for (double v : {0.01, 0.1, 1.0}) {
    const double ref = reference::hertz_contact(glass_m_eff(), 2e6, 15.0, v).restitution;
    const Collision fine = collide(15.0, v, 0.001);
    const Collision coarse = collide(15.0, v, 0.05);
    EXPECT_NEAR(fine.restitution, ref, 2e-3) << v;
    EXPECT_NEAR(coarse.restitution / ref, 1.0, 0.01) << v;
    EXPECT_LT(fine.restitution, last);
    last = fine.restitution;
  }
}

}  // namespace
}  // namespace scincus::dem
