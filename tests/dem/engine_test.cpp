// The engine: energy bookkeeping, friction dynamics, determinism, assembled effects, history.
#include <random>

#include <gtest/gtest.h>

#include "dem/simulation.hpp"
#include "tests/dem/dem_test_support.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::dem {
namespace {

// 125 grains on a lattice in a closed 2 cm box with random velocities (seeded).
Particles gas(const Scene& s, double speed, unsigned seed) {
  Particles p;
  const double r = 0.5 * s.species[0].diameter_m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      for (int k = 0; k < 5; ++k) {
        p.add(0.002 + 0.004 * i, 0.002 + 0.004 * j, 0.002 + 0.004 * k, r, 0,
              s.species[0].density_kg_m3);
        p.vx.back() = speed * u(rng);
        p.vy.back() = speed * u(rng);
        p.vz.back() = speed * u(rng);
      }
    }
  }
  return p;
}

Scene closed_box() {
  Scene s = testing::glass_scene();
  s.container.size_m = {0.02, 0.02, 0.02};
  s.container.floor = s.container.ceiling = s.container.walls_x = s.container.walls_y = true;
  return s;
}

TEST(Energy, ConservedWithoutDampingAndFrictionOverTenThousandCollisions) {
  // Reference: exact conservation of KE + Σ 2/5 k δ^{5/2} for the undamped, frictionless Hertz
  // gas. Collisions are counted as contact-steps over steps per collision (t_c at the mean impact
  // speed). Velocity Verlet is symplectic, but the Hertz potential δ^{5/2} is not smooth at contact
  // onset, so each collision leaves an error that does not cancel: measured worst |ΔE/E| over 10⁴
  // collisions 7.7e-4 at the default dt = t_c/20 (of which a drift of −2.5e-4), 1.4e-4 at t_c/50,
  // 2.0e-5 at t_c/100 (no drift visible) — it falls as dt^2 to dt^3, the integrator's order, not a
  // force-continuity bug. The 1e-4 bound therefore holds from ≈ t_c/60; this test runs at t_c/100.
  Scene s = closed_box();
  s.species[0].g_n = 0.0;
  s.species[0].mu = 0.0;
  s.container.wall_mu = 0.0;
  Engine e = testing::make_engine(s, gas(s, 1.0, 7), 1, 0.01);
  const double e0 = testing::total_energy(e);
  const double t_c = hertz_collision_time(0.5 * e.particles().mass[0], 2e6, 1.0);
  double collisions = 0.0;
  double worst = 0.0;
  while (collisions < 1e4) {
    e.run(10);
    collisions += 10.0 * e.contacts() * e.dt() / t_c;
    worst = std::max(worst, std::abs(testing::total_energy(e) / e0 - 1.0));
  }
  EXPECT_LT(worst, 1e-4);
}

TEST(Energy, NeverGrowsInAClosedUndrivenBoxWithDamping) {
  Scene s = closed_box();
  s.contact.tangential = TangentialModel::cundall;
  Engine e = testing::make_engine(s, gas(s, 1.0, 3));
  double last = testing::total_energy(e);
  const double start = last;
  for (int block = 0; block < 100; ++block) {
    e.run(100);
    const double now = testing::total_energy(e);
    // Damping and friction only remove energy; 1e-6 relative allows the integrator's bounded
    // oscillation of the elastic energy inside one contact.
    EXPECT_LE(now, last + 1e-6 * start) << block;
    last = now;
  }
  EXPECT_LT(last, 0.9 * start);
}

TEST(Friction, SlidingSphereDeceleratesAtMuGAndRollsAtFiveSeventhsOfV0) {
  // Analytic: while sliding, dv/dt = −μ g and dω/dt = 5 μ g / (2 r); rolling starts when
  // v = r ω, at v = 5/7 v0 and t = 2 v0 / (7 μ g).
  Scene s = testing::glass_scene();
  s.container.floor = true;
  s.container.wall_mu = 0.3;
  s.gravity = GravitySettings{};
  const double g = 9.80665, mu = 0.3, v0 = 0.5;
  const double r = 1.5e-3;
  Particles p;
  p.add(0.01, 0.05, r, r, 0, 2470.0);
  const double delta_eq = std::pow(p.mass[0] * g / 2e6, 2.0 / 3.0);
  p.z[0] = r - delta_eq;
  p.vx[0] = v0;
  Engine e = testing::make_engine(s, p);
  const double t_roll = 2.0 * v0 / (7.0 * mu * g);
  const std::int64_t half = std::int64_t(0.5 * t_roll / e.dt());
  e.run(half);
  const double v_half = e.particles().vx[0];
  EXPECT_NEAR((v0 - v_half) / (e.time() * mu * g), 1.0, 0.01);
  e.run(3 * half);
  const double v_roll = e.particles().vx[0];
  EXPECT_NEAR(v_roll / (5.0 / 7.0 * v0), 1.0, 0.005);
  EXPECT_NEAR(e.particles().wy[0] * r / v_roll, 1.0, 0.005);  // rolling without slip
}

// A dense, moving system: 400 grains poured into a box under gravity.
Scene pour_scene(TangentialModel t) {
  Scene s = testing::glass_scene();
  s.container.size_m = {0.03, 0.03, 0.06};
  s.container.floor = s.container.walls_x = s.container.walls_y = true;
  s.gravity = GravitySettings{};
  s.contact.tangential = t;
  s.bed.count = 400;
  s.bed.seed = 11;
  s.species.push_back(s.species[0]);
  s.species[1].name = "large";
  s.species[1].diameter_m = 3.4e-3;
  s.species[0].number_fraction = s.species[1].number_fraction = 0.5;
  return s;
}

// Every per-grain state array, indexed by the grain's stable id (the engine reorders grains).
std::vector<double> state_by_id(const Engine& e) {
  const Particles& p = e.particles();
  const std::vector<const std::vector<double>*> arrays{&p.x,  &p.y,  &p.z,  &p.vx, &p.vy,
                                                       &p.vz, &p.wx, &p.wy, &p.wz, &p.fx,
                                                       &p.fy, &p.fz, &p.tx, &p.ty, &p.tz};
  std::vector<double> out(p.size() * arrays.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t a = 0; a < arrays.size(); ++a) {
      out[std::size_t(p.id[i]) * arrays.size() + a] = (*arrays[a])[i];
    }
  }
  return out;
}

TEST(Determinism, OneAndTwoThreadsGiveIdenticalResults) {
  for (auto t : {TangentialModel::coulomb, TangentialModel::cundall}) {
    const Scene s = pour_scene(t);
    Particles grains = generate_grains(s);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    for (std::size_t i = 0; i < grains.size(); ++i) {
      grains.vx[i] = u(rng), grains.vy[i] = u(rng), grains.vz[i] = u(rng);
    }
    Engine one = testing::make_engine(s, grains, 1);
    one.run(400);
    EXPECT_GT(one.neighbour_builds(), 2);
    // Two threads: one block boundary; three: a middle block with cross pairs both ways. Walls
    // and the closing kick run per block inside the force region, gravity is fused into the kick.
    for (int threads : {2, 3}) {
      Engine many = testing::make_engine(s, grains, threads);
      many.run(400);
      EXPECT_EQ(state_by_id(one), state_by_id(many)) << threads << " threads";  // bit for bit
    }
  }
}

TEST(Determinism, SwimmerRunIsTheSameOnOneAndTwoThreads) {
  // With an intruder the closing kick runs after the (serial) body forces, outside the force
  // region: the other path through the step. tiny_swimmer.toml, a quarter cycle.
  Scene s = load_scene(scincus::testing::source_dir() / "dem" / "scenes" / "tiny_swimmer.toml");
  s.run.duration_s = 0.25 / s.swimmer->f_hz;
  const Particles bed = prepare_bed(s, generate_grains(s), 1).grains;
  RunOptions options;
  options.threads = 1;
  const RunResult one = run_scene_on(s, bed, options);
  options.threads = 2;
  const RunResult two = run_scene_on(s, bed, options);
  ASSERT_TRUE(one.swimmer && two.swimmer);
  ASSERT_GT(one.swimmer->times_s.size(), 10u);
  EXPECT_EQ(one.swimmer->x_m, two.swimmer->x_m);
  EXPECT_EQ(one.swimmer->heading_rad, two.swimmer->heading_rad);
  EXPECT_TRUE(one.swimmer->torque.values == two.swimmer->torque.values);
}

TEST(Determinism, SameSeedSameResultsAndAnotherSeedDiffers) {
  const Scene s = pour_scene(TangentialModel::coulomb);
  Engine a = testing::make_engine(s, generate_grains(s));
  Engine b = testing::make_engine(s, generate_grains(s));
  a.run(1000);
  b.run(1000);
  EXPECT_EQ(state_by_id(a), state_by_id(b));
  Scene other = s;
  other.bed.seed = 12;
  Engine c = testing::make_engine(other, generate_grains(other));
  c.run(1000);
  EXPECT_NE(state_by_id(a), state_by_id(c));
}

bool has(const std::vector<std::string>& v, const std::string& name) {
  return std::find(v.begin(), v.end(), name) != v.end();
}

TEST(Effects, UndeclaredEffectsAreAbsentFromTheStep) {
  Scene s = testing::glass_scene();
  s.contact.rotation = false;
  s.contact.tangential = TangentialModel::none;
  Particles p;
  p.add(0.05, 0.05, 0.05, 1.5e-3, 0, 2470.0);
  auto bare = testing::make_engine(s, p).effects();
  EXPECT_EQ(bare, std::vector<std::string>{"HertzNormal"});
  s.gravity = GravitySettings{};
  s.container.floor = true;
  s.contact.rotation = true;
  s.contact.tangential = TangentialModel::cundall;
  const auto full = testing::make_engine(s, p).effects();
  EXPECT_TRUE(has(full, "Gravity"));
  EXPECT_TRUE(has(full, "Wall:floor"));
  EXPECT_FALSE(has(full, "Wall:ceiling"));
  EXPECT_TRUE(has(full, "CundallHistory"));
  EXPECT_TRUE(has(full, "ParticleRotation"));
  EXPECT_FALSE(has(full, "CoulombFriction"));
}

TEST(Effects, RotationIsIrrelevantWithoutFriction) {
  // With μ = 0 no contact makes a torque, so turning rotation off leaves every result unchanged.
  Scene s = pour_scene(TangentialModel::coulomb);
  for (auto& sp : s.species) sp.mu = 0.0;
  s.container.wall_mu = 0.0;
  const Particles grains = generate_grains(s);
  Engine with = testing::make_engine(s, grains);
  s.contact.rotation = false;
  Engine without = testing::make_engine(s, grains);
  with.run(2000);
  without.run(2000);
  for (std::size_t i = 0; i < grains.size(); ++i) {
    ASSERT_EQ(with.particles().x[i], without.particles().x[i]);
    ASSERT_EQ(with.particles().z[i], without.particles().z[i]);
  }
}

TEST(CundallHistory, KeptAcrossNeighbourRebuildsAndReordering) {
  // Two grains pressed together and sheared: the spring must survive a rebuild that reorders
  // them (grain 0 sits at larger x, so sorting by cell swaps the pair).
  Scene s = testing::glass_scene();
  s.contact.tangential = TangentialModel::cundall;
  s.species[0].mu = 0.5;
  s.species[0].g_n = 0.0;
  const double r = 1.5e-3;
  Particles p;
  p.add(0.05 + 0.03, 0.05, 0.05 + r * 0.999, r, 0, 2470.0);
  p.add(0.05 + 0.03, 0.05, 0.05 - r * 0.999, r, 0, 2470.0);
  p.x[1] -= 0.03;
  p.x[0] -= 0.03 - 1e-9;  // same column, grain 0 slightly to +x
  p.vx = {1e-3, -1e-3};
  Engine plain = testing::make_engine(s, p);
  Engine rebuilt = testing::make_engine(s, p);
  for (int i = 0; i < 40; ++i) {
    plain.step();
    rebuilt.invalidate_neighbours();
    rebuilt.step();
  }
  const auto a = state_by_id(plain), b = state_by_id(rebuilt);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-12 * (1 + std::abs(a[k])));
  // And the tangential spring is doing work: the x velocities were slowed.
  EXPECT_LT(std::abs(plain.particles().vx[0]), 1e-3);
}

}  // namespace
}  // namespace scincus::dem
