// Intruders on tiny beds (sizes in the scene files): rod drag trends and the swimmer.
#include <map>
#include <tuple>

#include <gtest/gtest.h>

#include "dem/intruders.hpp"
#include "dem/simulation.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::dem {
namespace {

std::filesystem::path scene_path(const std::string& name) {
  return scincus::testing::source_dir() / "dem" / "scenes" / name;
}

TEST(SphereBox, ContactGeometry) {
  BodyBox b;
  b.axis[0] = {1, 0, 0};
  b.axis[1] = {0, 1, 0};
  b.axis[2] = {0, 0, 1};
  b.half = {0.01, 0.004, 0.004};
  Vec3 point, normal;
  double overlap = 0.0;
  // Above the top face by 0.5 mm less than the radius: constructed ground truth.
  ASSERT_TRUE(sphere_box_contact(b, {0.002, 0.0, 0.004 + 1.0e-3}, 1.5e-3, point, normal, overlap));
  EXPECT_NEAR(normal.z, 1.0, 1e-15);
  EXPECT_NEAR(overlap, 0.5e-3, 1e-15);
  EXPECT_NEAR(point.z, 0.004, 1e-15);
  EXPECT_FALSE(sphere_box_contact(b, {0.0, 0.0, 0.004 + 1.6e-3}, 1.5e-3, point, normal, overlap));
  // Off a corner edge: distance to the edge, normal along the diagonal.
  ASSERT_TRUE(sphere_box_contact(b, {0.011, 0.0, 0.005}, 1.5e-3, point, normal, overlap));
  EXPECT_NEAR(normal.x, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(overlap, 1.5e-3 - std::sqrt(2e-6), 1e-12);
}

// One tiny bed (dem/scenes/tiny_rod_drag.toml: 3000 grains of 3.0/3.4 mm glass in a 6 x 6 cm box,
// rod 30 x 8 x 8 mm), prepared once and shared by the drags; each drag is memoized.
struct RodBed {
  Scene scene = load_scene(scene_path("tiny_rod_drag.toml"));
  Particles grains = prepare_bed(scene, generate_grains(scene), 1).grains;
};
const RodBed& rod_bed() {
  static const RodBed bed;
  return bed;
}

DragRow drag(double psi_deg, double depth_m, double speed_m_s, double duration_s) {
  static std::map<std::tuple<double, double, double, double>, DragRow> memo;
  const auto key = std::make_tuple(psi_deg, depth_m, speed_m_s, duration_s);
  if (auto it = memo.find(key); it != memo.end()) return it->second;
  Scene s = rod_bed().scene;
  s.intruders[0].psi_deg = psi_deg;
  s.intruders[0].depth_m = depth_m;
  s.intruders[0].speed_m_s = speed_m_s;
  s.run.duration_s = duration_s;
  RunOptions options;
  options.threads = 1;
  const RunResult r = run_scene_on(s, rod_bed().grains, options);
  EXPECT_LT(r.max_overlap_over_radius, 0.02);
  return memo[key] = drag_components(r.intruders.at(0), depth_m);
}

TEST(RodDrag, ForceRisesLinearlyWithDepth) {
  // Granular drag grows with the hydrostatic-like pressure, ∝ depth (REFERENCE.md §4): a linear
  // fit over three depths has R² > 0.95 (the bar for a small, noisy bed).
  const std::vector<double> depths{0.008, 0.0115, 0.015};
  std::vector<double> f;
  for (double d : depths) f.push_back(drag(90.0, d, 0.1, 0.08).f_perp_n);
  const double mx = (depths[0] + depths[1] + depths[2]) / 3, my = (f[0] + f[1] + f[2]) / 3;
  double sxy = 0, sxx = 0, syy = 0;
  for (int i = 0; i < 3; ++i) {
    sxy += (depths[i] - mx) * (f[i] - my);
    sxx += (depths[i] - mx) * (depths[i] - mx);
    syy += (f[i] - my) * (f[i] - my);
  }
  const double r2 = sxy * sxy / (sxx * syy);
  EXPECT_GT(r2, 0.95) << f[0] << " " << f[1] << " " << f[2];
  EXPECT_GT(sxy, 0.0);
}

TEST(RodDrag, AnisotropicPerpendicularOverParallel) {
  // Granular drag anisotropy (REFERENCE.md §3): F⊥ at 90° exceeds F∥ at 0° by more than 2.
  const DragRow along = drag(0.0, 0.0115, 0.1, 0.08);
  const DragRow across = drag(90.0, 0.0115, 0.1, 0.08);
  EXPECT_GT(across.f_perp_n, 2.0 * along.f_par_n) << across.f_perp_n << " " << along.f_par_n;
}

// DISABLED, and reported: on this tiny bed the rod sits 1.15 cm deep, where the pressure is only
// ~170 Pa, so the inertial number I = (v / w) d / sqrt(P / rho) is ~0.3 at 20 cm/s and ~0.08 at
// 5 cm/s: the dense-inertial regime, where granular friction rises with I. Measured here: F(20
// cm/s) / F(5 cm/s) = 1.5 (docs/dem.md). The seed's rate independence holds at I < ~0.05 (their
// 16 mm rod at 7.6 cm depth), which needs a bed of ~10^4 grains: bench/dem, not a unit test.
TEST(RodDrag, DISABLED_SpeedIndependentBetweenFiveAndTwentyCmPerSecond) {
  const DragRow slow = drag(90.0, 0.0115, 0.05, 0.24);
  const DragRow fast = drag(90.0, 0.0115, 0.2, 0.06);
  EXPECT_NEAR(fast.f_perp_n / slow.f_perp_n, 1.0, 0.10);
}

TEST(Swimmer, MovesForwardAndTorquesPeakMidBody) {
  // tiny_swimmer.toml: 8 segments, robot wave at A/λ = 0.2, ξ = 1, in 2000 6 mm plastic beads.
  const Scene s = load_scene(scene_path("tiny_swimmer.toml"));
  RunOptions options;
  options.threads = 1;
  const RunResult r = run_scene(s, options);
  ASSERT_TRUE(r.swimmer.has_value());
  EXPECT_GT(r.swimmer->eta, 0.0);
  // RMS joint torque over time at each position: zero at the free ends (s = 0, L) by the body's
  // free boundary, largest in the middle third.
  const auto& tau = r.swimmer->torque;
  ASSERT_GT(tau.time_count(), 10);
  std::vector<double> rms(std::size_t(tau.position_count()), 0.0);
  for (int c = 0; c < tau.position_count(); ++c) {
    for (int t = 0; t < tau.time_count(); ++t)
      rms[std::size_t(c)] += tau.values(t, c) * tau.values(t, c);
  }
  const int n = tau.position_count();
  EXPECT_EQ(rms.front(), 0.0);
  EXPECT_EQ(rms.back(), 0.0);
  const int peak = int(std::max_element(rms.begin(), rms.end()) - rms.begin());
  EXPECT_GE(peak, n / 3) << peak;
  EXPECT_LE(peak, 2 * n / 3) << peak;
  EXPECT_LT(rms[1], 0.7 * rms[std::size_t(peak)]);
  EXPECT_LT(rms[std::size_t(n - 2)], 0.7 * rms[std::size_t(peak)]);
  EXPECT_EQ(tau.sign_convention, core::kTorqueSign);
}

}  // namespace
}  // namespace scincus::dem
