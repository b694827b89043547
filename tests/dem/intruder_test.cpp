// Intruders on tiny beds (sizes in the scene files): rod drag trends and the swimmer.
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "core/hdf5_file.hpp"
#include "dem/effect_registry.hpp"
#include "dem/intruders.hpp"
#include "dem/lammps_import.hpp"
#include "dem/simulation.hpp"
#include "tests/dem/rod_drag_support.hpp"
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
  EXPECT_LE(r.overlap_p99_over_radius, 0.01);
  EXPECT_LT(r.max_overlap_over_radius, 0.05);
  return memo[key] = drag_components(r.intruders.at(0), depth_m);
}

TEST(RodDrag, AnisotropicPerpendicularOverParallel) {
  // Granular drag anisotropy (docs/REFERENCE.md §3): F⊥ at 90° exceeds F∥ at 0° by more than 2.
  const DragRow along = drag(0.0, 0.0115, 0.1, 0.08);
  const DragRow across = drag(90.0, 0.0115, 0.1, 0.08);
  EXPECT_GT(across.f_perp_n, 2.0 * along.f_par_n) << across.f_perp_n << " " << along.f_par_n;
}

TEST(RodDrag, ForceRisesLinearlyWithDepth) {
  // Granular drag grows with the hydrostatic pressure, ∝ depth (docs/REFERENCE.md §4): a linear
  // fit over three depths has R² > 0.95. On the slab of tiny_rod_speed.toml (5.2 cm deep), rod
  // centre 1, 2, 3 cm deep (the deepest 1.8 cm above the floor), 0.1 m/s, the steady window
  // block-averaged. Measured: 0.130 ± 0.008, 0.219 ± 0.012, 0.349 ± 0.013 N, R² = 0.988. The
  // tiny 2.6 cm bed used before put the deepest rod 7 mm above the floor, where confinement, not
  // depth, sets the drag, and one 8 mm drag per depth (SE ≈ 7 %) made R² a coin toss (0.81 with
  // the current engine, > 0.95 with the last one).
  const std::vector<double> depths{0.010, 0.020, 0.030};
  std::vector<double> f;
  for (double d : depths) {
    const SeriesMean m = testing::steady_drag("tiny_rod_speed.toml", 0.1, 0.022, 0.01, d);
    std::printf("depth %.3f m: F %.4g +- %.2g N\n", d, m.mean, m.standard_error);
    f.push_back(m.mean);
  }
  const double mx = (depths[0] + depths[1] + depths[2]) / 3, my = (f[0] + f[1] + f[2]) / 3;
  double sxy = 0, sxx = 0, syy = 0;
  for (int i = 0; i < 3; ++i) {
    sxy += (depths[std::size_t(i)] - mx) * (f[std::size_t(i)] - my);
    sxx += (depths[std::size_t(i)] - mx) * (depths[std::size_t(i)] - mx);
    syy += (f[std::size_t(i)] - my) * (f[std::size_t(i)] - my);
  }
  const double r2 = sxy * sxy / (sxx * syy);
  EXPECT_GT(r2, 0.95) << f[0] << " " << f[1] << " " << f[2];
  EXPECT_GT(sxy, 0.0);
}

TEST(Swimmer, MovesForwardAndTorquesPeakMidBody) {
  // tiny_swimmer.toml: 8 segments, robot wave at A/λ = 0.2, ξ = 1, in 2000 6 mm plastic beads.
  const Scene s = load_scene(scene_path("tiny_swimmer.toml"));
  RunOptions options;
  options.threads = 1;
  const RunResult r = run_scene(s, options);
  ASSERT_TRUE(r.swimmer.has_value());
  EXPECT_GT(r.swimmer->eta, 0.0);
  // The overlap gate during the run (grain pairs, walls and the body's contacts).
  std::printf("tiny_swimmer: overlap/r p99 %.4f, max %.4f\n", r.overlap_p99_over_radius,
              r.max_overlap_over_radius);
  EXPECT_LE(r.overlap_p99_over_radius, 0.01);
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
  // The depth is fixed here (free_depth off): the recorded height is the declared depth below the
  // bed surface at every sample, and the run file carries it with its units.
  const auto& z = r.swimmer->z_m;
  ASSERT_EQ(z.size(), r.swimmer->times_s.size());
  EXPECT_NEAR(z.front(), r.surface_z_m - s.swimmer->depth_m, 1e-4);
  EXPECT_EQ(z.back(), z.front());
  scincus::testing::TempDir dir;
  write_run(dir / "run.h5", s, r);
  const core::Hdf5File h5(dir / "run.h5", core::Hdf5File::Mode::read);
  EXPECT_EQ(h5.read_doubles("/dem/swimmer/z_m", 1), z);
  EXPECT_EQ(h5.info("/dem/swimmer/z_m").units, "m");
}

TEST(Swimmer, FreeDepthFallsAtGWhenNoGrainTouchesIt) {
  // Constructed ground truth: with swimmer.free_depth and no grain in reach, the only vertical
  // force is gravity, so the recorded centre-of-mass height is a parabola with curvature g
  // (symplectic Euler integrates a constant force exactly up to an O(dt) offset of the linear
  // term), and the horizontal centre of mass, free of external force, does not move.
  Scene s = load_scene(scene_path("tiny_swimmer.toml"));
  s.container.size_m[2] = 0.5;
  s.swimmer->free_depth = true;
  Particles far;  // one grain in a corner, far from the body: it only sets the surface height
  far.add(0.003, 0.003, 0.40, 0.5 * s.species[0].diameter_m, 0, s.species[0].density_kg_m3);
  EngineOptions options;
  options.dt_s = scene_time_step(s);
  options.skin_m = scene_skin(s);
  options.threads = 1;
  Engine e(s, far, options);
  const SetupContext setup = setup_context(s, far);
  assemble_run_effects(s, e, setup);
  e.run(std::int64_t(0.1 / e.dt()));
  const SwimmerRecord* rec = swimmer_record(e);
  ASSERT_NE(rec, nullptr);
  ASSERT_GT(rec->z_m.size(), 50u);
  // Least-squares parabola z = c0 + c1 t + c2 t² through the samples.
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < rec->z_m.size(); ++i) {
    const double t = rec->times_s[i];
    const Eigen::Vector3d row(1.0, t, t * t);
    ata += row * row.transpose();
    atb += row * rec->z_m[i];
  }
  const Eigen::Vector3d c = ata.ldlt().solve(atb);
  EXPECT_NEAR(2.0 * c[2], s.gravity->acceleration_m_s2[2], 1e-6 * 9.81);
  EXPECT_NEAR(rec->z_m.front(), setup.bed_surface_z_m - s.swimmer->depth_m, 1e-4);
  EXPECT_NEAR(rec->x_m.back(), rec->x_m.front(), 1e-12);
  EXPECT_NEAR(rec->y_m.back(), rec->y_m.front(), 1e-12);
}

}  // namespace
}  // namespace scincus::dem
