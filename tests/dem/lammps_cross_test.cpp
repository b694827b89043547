// Cross-validation of scincus's DEM engine against LAMMPS on exported decks (issue #8):
// a two-particle collision against an accurate integration of the contact law, a small rod drag in
// both engines, and one versus two MPI ranks. Skipped with a reason when `lmp` is absent.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "dem/bed.hpp"
#include "dem/contact.hpp"
#include "dem/engine.hpp"
#include "dem/lammps_export.hpp"
#include "dem/lammps_import.hpp"
#include "dem/simulation.hpp"
#include "tests/dem/lammps_test_support.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::dem {
namespace {

// --- two-particle collision -----------------------------------------------------------------

// An unlike pair (3.0 and 3.4 mm, different k and G_n) so the mixed coefficients are tested too;
// no gravity, walls or friction; dt = 1/500 of the collision time.
Scene collision_scene() {
  return parse_scene(R"(
[container]
size_m = [0.05, 0.05, 0.05]
floor = false
walls_x = false
walls_y = false
[[species]]
name = "small"
diameter_m = 0.0030
number_fraction = 0.5
k = 2.0e6
g_n = 15.0
[[species]]
name = "large"
diameter_m = 0.0034
number_fraction = 0.5
k = 2.4e6
g_n = 18.0
[contact]
tangential = "none"
rotation = false
[run]
duration_s = 5e-4
dt_fraction = 0.002
expected_speed_m_s = 0.1
)",
                     "collision.toml");
}

struct Collision {
  double max_overlap_m = 0.0;
  double rebound_speed_m_s = 0.0;  // relative speed after the contact
};

// Reference: the relative motion m_eff δ'' = −max(0, k δ^{3/2} + G_n δ' δ^{1/2}) integrated with
// classical RK4 at 2·10^5 steps per collision (error far below 1e-6 relative), starting at
// contact with δ' = v.
Collision reference_collision(double m_eff, double k, double g_n, double v) {
  auto accel = [&](double d, double dd) {
    if (d <= 0.0) return 0.0;
    return -std::max(0.0, k * d * std::sqrt(d) + g_n * dd * std::sqrt(d)) / m_eff;
  };
  const double h = hertz_collision_time(m_eff, k, v) / 2e5;
  double d = 0.0, dd = v;
  Collision c;
  for (int i = 0; i < 1'000'000 && (d > 0.0 || i == 0); ++i) {
    const double k1d = dd, k1v = accel(d, dd);
    const double k2d = dd + 0.5 * h * k1v, k2v = accel(d + 0.5 * h * k1d, dd + 0.5 * h * k1v);
    const double k3d = dd + 0.5 * h * k2v, k3v = accel(d + 0.5 * h * k2d, dd + 0.5 * h * k2v);
    const double k4d = dd + h * k3v, k4v = accel(d + h * k3d, dd + h * k3v);
    d += h / 6 * (k1d + 2 * k2d + 2 * k3d + k4d);
    dd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    c.max_overlap_m = std::max(c.max_overlap_m, d);
  }
  c.rebound_speed_m_s = -dd;
  return c;
}

constexpr double kImpact = 0.1;  // relative speed, m/s
constexpr double kGap = 2e-6;    // initial surface gap, m

Particles collision_pair(const Scene& scene) {
  Particles p;
  const double r1 = 0.5 * scene.species[0].diameter_m, r2 = 0.5 * scene.species[1].diameter_m;
  p.add(0.025 - r1 - 0.5 * kGap, 0.025, 0.025, r1, 0, scene.species[0].density_kg_m3);
  p.add(0.025 + r2 + 0.5 * kGap, 0.025, 0.025, r2, 1, scene.species[1].density_kg_m3);
  // Equal and opposite momenta: the centre of mass stays put.
  const double m1 = p.mass[0], m2 = p.mass[1];
  p.vx[0] = kImpact * m2 / (m1 + m2);
  p.vx[1] = -kImpact * m1 / (m1 + m2);
  return p;
}

double m_eff_of(const Particles& p) {
  return p.mass[0] * p.mass[1] / (p.mass[0] + p.mass[1]);
}

TEST(LammpsCross, TwoParticleCollisionMatchesTheAccurateSolution) {
  SCINCUS_REQUIRE_LAMMPS();
  const Scene scene = collision_scene();
  const Particles pair = collision_pair(scene);
  const double m_eff = m_eff_of(pair);
  const double k = 0.5 * (scene.species[0].k + scene.species[1].k);
  const double g_n = 0.5 * (scene.species[0].g_n + scene.species[1].g_n);
  const Collision ref = reference_collision(m_eff, k, g_n, kImpact);

  // LAMMPS: the exported deck plus per-step output of the centre distance and the first grain's
  // velocity.
  testing::TempDir dir;
  LammpsDeck deck = make_lammps_deck(scene, pair);
  const std::string probe =
      "variable gap equal bound(all,xmax)-bound(all,xmin)\n"
      "group first id 1\ngroup second id 2\n"
      "variable vrel equal vcm(first,x)-vcm(second,x)\n"
      "fix probe all ave/time 1 1 1 v_gap v_vrel v_vrel file collision.txt format \" %.17g\"\n";
  const auto at = deck.input.find("\nrun ");
  ASSERT_NE(at, std::string::npos);
  deck.input.insert(at + 1, probe);
  write_lammps_deck(dir.path(), deck, "");
  ASSERT_EQ(testing::run_lammps(dir.path()), 0) << testing::read_file(dir / "lmp.out");
  std::vector<double> t;
  std::vector<Vec3> rows;
  read_ave_time_file(dir / "collision.txt", deck.dt_s, t, rows);
  const double r_sum = pair.radius[0] + pair.radius[1];
  Collision lammps;
  for (const auto& row : rows) lammps.max_overlap_m = std::max(lammps.max_overlap_m, r_sum - row.x);
  lammps.rebound_speed_m_s = -rows.back().y;
  ASSERT_GT(rows.back().x, r_sum) << "the run must end after the contact";

  // scincus's engine on the same pair, the same dt.
  EngineOptions options;
  options.dt_s = scene_time_step(scene);
  options.skin_m = scene_skin(scene);
  options.threads = 1;
  Engine engine(scene, pair, options);
  Collision scincus;
  for (std::int64_t s = 0; s < deck.steps; ++s) {
    engine.step();
    const auto& p = engine.particles();
    const double d = r_sum - std::abs(p.x[1] - p.x[0]);
    scincus.max_overlap_m = std::max(scincus.max_overlap_m, d);
  }
  {
    const auto& p = engine.particles();
    const int first = p.id[0] == 0 ? 0 : 1;
    scincus.rebound_speed_m_s = -(p.vx[std::size_t(first)] - p.vx[std::size_t(1 - first)]);
  }
  std::printf(
      "collision: max overlap ref %.9g, LAMMPS %.9g, scincus %.9g m; rebound ref %.9g, "
      "LAMMPS %.9g, scincus %.9g m/s (restitution %.5f)\n",
      ref.max_overlap_m, lammps.max_overlap_m, scincus.max_overlap_m, ref.rebound_speed_m_s,
      lammps.rebound_speed_m_s, scincus.rebound_speed_m_s, ref.rebound_speed_m_s / kImpact);
  // 0.1 %: the bound asked for. At 500 steps per collision, velocity Verlet's error is O(dt²) ≈ 1e-5.
  EXPECT_NEAR(lammps.max_overlap_m, ref.max_overlap_m, 1e-3 * ref.max_overlap_m);
  EXPECT_NEAR(lammps.rebound_speed_m_s, ref.rebound_speed_m_s, 1e-3 * ref.rebound_speed_m_s);
  EXPECT_NEAR(scincus.max_overlap_m, lammps.max_overlap_m, 1e-3 * lammps.max_overlap_m);
  EXPECT_NEAR(scincus.rebound_speed_m_s, lammps.rebound_speed_m_s, 1e-3 * lammps.rebound_speed_m_s);
}

// --- rod drag -----------------------------------------------------------------------------

// A few hundred beads and a rod at 90° dragged 18 mm (six grain diameters; drag is speed-
// independent below ≈ 0.4 m/s, docs/REFERENCE.md §3): seconds of CPU per engine.
constexpr const char* kDragScene = R"(
[container]
size_m = [0.045, 0.020, 0.030]
wall_mu = 0.1
[[species]]
name = "glass"
diameter_m = 0.003
[contact]
tangential = "coulomb"
body_mu = 0.27
[gravity]
[[intruder]]
name = "rod"
size_m = [0.008, 0.004, 0.004]
depth_m = 0.006
psi_deg = 90.0
speed_m_s = 0.3
start_x_m = 0.008
[recorders]
interval_s = 1e-4
[run]
duration_s = 0.06
dt_fraction = 0.1
)";

Scene drag_scene() {
  return parse_scene(kDragScene, "drag.toml");
}

// A face-centred cubic stack of touching grains (a stable packing that needs no settling run),
// 5 layers deep, filling the box footprint.
Particles lattice_bed(const Scene& scene) {
  Particles p;
  const double d = scene.species[0].diameter_m * 1.0001, r = 0.5 * scene.species[0].diameter_m;
  const double a = d * std::sqrt(2.0);  // cube edge: nearest neighbours at a/√2 = d
  const auto& box = scene.container.size_m;
  const double offs[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int k = 0; k < 4; ++k) {
    for (int j = 0; j < 8; ++j) {
      for (int i = 0; i < 16; ++i) {
        for (const auto& o : offs) {
          const double x = r + (i + o[0]) * a, y = r + (j + o[1]) * a, z = r + (k + o[2]) * a;
          if (x > box[0] - r || y > box[1] - r || z > 0.0135) continue;
          p.add(x, y, z, r, 0, scene.species[0].density_kg_m3);
        }
      }
    }
  }
  return p;
}

struct DragMean {
  SeriesMean fx;
};

DragMean mean_drag(const IntruderSummary& rod, double duration) {
  std::vector<double> fx;
  for (const auto& f : rod.forces_n) fx.push_back(f.x);
  return {block_mean(rod.times_s, fx, 0.5 * duration)};
}

class LammpsDrag : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!testing::on_path("lmp")) return;
    scene_ = new Scene(drag_scene());
    bed_ = new Particles(lattice_bed(*scene_));
    dir_ = new testing::TempDir();
    const LammpsDeck deck = make_lammps_deck(*scene_, *bed_);
    steps_ = deck.steps;
    write_lammps_deck(dir_->path() / "np1", deck, kDragScene);
    write_lammps_deck(dir_->path() / "np2", deck, kDragScene);
    one_rank_status_ = testing::run_lammps(dir_->path() / "np1", 1);
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete bed_;
    delete scene_;
  }
  static DragMean imported(const std::string& sub) {
    const LammpsRun run = read_lammps_run(dir_->path() / sub);
    EXPECT_EQ(run.result.intruders.size(), 1u);
    return mean_drag(run.result.intruders.at(0), double(run.result.steps) * run.result.dt_s);
  }
  static inline Scene* scene_ = nullptr;
  static inline Particles* bed_ = nullptr;
  static inline testing::TempDir* dir_ = nullptr;
  static inline std::int64_t steps_ = 0;
  static inline int one_rank_status_ = -1;
};

void print_comparison(const char* what, const SeriesMean& a, const char* a_name,
                      const SeriesMean& b, const char* b_name) {
  const double diff = a.mean - b.mean;
  const double se = std::hypot(a.standard_error, b.standard_error);
  std::printf(
      "%s: mean F_x %s %.6g +- %.2g N, %s %.6g +- %.2g N (%d samples, %d blocks); "
      "difference %.4g +- %.2g N (%.2f %%)\n",
      what, a_name, a.mean, a.standard_error, b_name, b.mean, b.standard_error, a.samples, a.blocks,
      diff, se, 100.0 * diff / b.mean);
}

// Independent implementation: the same scene and bed in LAMMPS and in scincus's engine. Both are
// chaotic after a few grain collisions, so the bound is statistical: the difference of the mean
// drags over the second half must lie within 3 combined block-averaged standard errors (printed).
// The issue's 5 % bound needs a run whose statistical error is below ≈ 1.5 %; on this few-hundred-
// grain scene the error is ≈ 25 % (one rank against two ranks of LAMMPS differ as much), so 5 % is
// checked on the bench scale, not here (docs/SCALING.md).
TEST_F(LammpsDrag, MeanDragAgreesWithScincusWithinStatisticalError) {
  SCINCUS_REQUIRE_LAMMPS();
  ASSERT_EQ(one_rank_status_, 0) << testing::read_file(dir_->path() / "np1" / "lmp.out");
  const DragMean lammps = imported("np1");
  RunOptions options;
  options.threads = 1;
  const RunResult run = run_scene_on(*scene_, *bed_, options);
  ASSERT_EQ(run.intruders.size(), 1u);
  ASSERT_EQ(run.steps, steps_);
  const DragMean scincus = mean_drag(run.intruders[0], double(run.steps) * run.dt_s);
  print_comparison("rod drag", scincus.fx, "scincus", lammps.fx, "LAMMPS");
  ASSERT_LT(lammps.fx.mean, 0.0);  // the grains resist the rod moving along +x
  ASSERT_LT(scincus.fx.mean, 0.0);
  const double se = std::hypot(scincus.fx.standard_error, lammps.fx.standard_error);
  EXPECT_LT(std::abs(scincus.fx.mean - lammps.fx.mean), 3.0 * se);
}

// Same deck on two MPI ranks: the mean drag must agree with one rank within 3 combined standard
// errors (the runs differ from the first reordered force sum on, then statistically).
TEST_F(LammpsDrag, TwoRanksGiveTheSameMeanDrag) {
  SCINCUS_REQUIRE_LAMMPS();
  SCINCUS_REQUIRE_MPIRUN();
  ASSERT_EQ(one_rank_status_, 0);
  ASSERT_EQ(testing::run_lammps(dir_->path() / "np2", 2), 0)
      << testing::read_file(dir_->path() / "np2" / "lmp.out");
  const DragMean one = imported("np1"), two = imported("np2");
  print_comparison("ranks", two.fx, "2 ranks", one.fx, "1 rank");
  const double se = std::hypot(one.fx.standard_error, two.fx.standard_error);
  EXPECT_LT(std::abs(two.fx.mean - one.fx.mean), 3.0 * se + 1e-9 * std::abs(one.fx.mean));
}

// --- rod drag on a settled slab, for the 5 % bound -------------------------------------------

// A settled bidisperse bed of 3 mm glass (papers' law, docs/REFERENCE.md §4) in a 14 × 2.1 cm slab
// the rod spans (1 mm gaps), rod centre 1.5 cm deep, dragged 10 cm at 0.2 m/s: the long steady
// window (8 cm, ≈ 27 grain diameters) brings the block-averaged error of each mean to ≈ 4 %.
// dt = t_c/10 in both engines (the same dt). Measured (3514 grains, 41 207 steps, 56 s CPU for
// both): scincus −0.2469 ± 0.009 N, LAMMPS −0.2472 ± 0.011 N; paired difference +0.11 % ± 2.1 %
// (unpaired ± 5.7 %: each run's block error carries the drag's trend along the travel). Three
// beds (SCINCUS_DEM_LONG=3): the per-bed differences −0.1, +1.9, −0.4 %.
constexpr const char* kSlabScene = R"(
[container]
size_m = [0.14, 0.021, 0.16]
wall_mu = 0.1
[[species]]
name = "glass_3.0"
diameter_m = 0.0030
number_fraction = 0.5
[[species]]
name = "glass_3.4"
diameter_m = 0.0034
number_fraction = 0.5
[contact]
tangential = "coulomb"
body_mu = 0.27
[gravity]
[bed]
count = 3600
seed = 3
settle_ke_per_grain_j = 1e-9
max_settle_s = 0.6
[[intruder]]
name = "rod"
size_m = [0.019, 0.008, 0.008]
depth_m = 0.015
psi_deg = 90.0
speed_m_s = 0.2
start_x_m = 0.015
[recorders]
interval_s = 2e-4
[run]
duration_s = 0.5
dt_fraction = 0.1
)";

// About a minute of CPU for both engines on one bed: it runs in the Release suite with one bed,
// and under the sanitizers (about ten times slower) only on request. SCINCUS_DEM_LONG=N runs N
// independent beds (bed seeds 3, 4, ...) and pools them: the mean of the per-bed differences, its
// error the per-bed errors combined (independent beds).
TEST(LammpsSlabDrag, MeanDragAgreesWithinFivePercent) {
  SCINCUS_REQUIRE_LAMMPS();
  const char* long_runs = std::getenv("SCINCUS_DEM_LONG");
#ifdef SCINCUS_SANITIZED
  if (long_runs == nullptr) {
    GTEST_SKIP() << "sanitizer build: a 3600-grain drag in two engines takes ~10 min here; it runs "
                    "in the Release suite (set SCINCUS_DEM_LONG=1 to run it anyway)";
  }
#endif
  const int beds = long_runs ? std::max(1, std::atoi(long_runs)) : 1;
  double sum_diff = 0.0, sum_var = 0.0, sum_lammps = 0.0;
  for (int b = 0; b < beds; ++b) {
    Scene scene = parse_scene(kSlabScene, "slab.toml");
    scene.bed.seed += b;
    const Particles bed = prepare_bed(scene, generate_grains(scene), 1).grains;
    testing::TempDir dir;
    const LammpsDeck deck = make_lammps_deck(scene, bed);
    write_lammps_deck(dir.path(), deck, kSlabScene);
    ASSERT_EQ(testing::run_lammps(dir.path(), 1), 0) << testing::read_file(dir / "lmp.out");
    const LammpsRun lammps_run = read_lammps_run(dir.path());
    RunOptions options;
    options.threads = 1;
    const RunResult run = run_scene_on(scene, bed, options);
    ASSERT_EQ(run.steps, deck.steps);
    // Steady window: after the first 2 cm of travel (the start-up transient).
    const double from_s = 0.02 / scene.intruders[0].speed_m_s;
    auto steady = [&](const IntruderSummary& rod) {
      std::vector<double> fx;
      for (const auto& f : rod.forces_n) fx.push_back(f.x);
      return block_mean(rod.times_s, fx, from_s, 10);
    };
    const IntruderSummary& rod_ours = run.intruders.at(0);
    const IntruderSummary& rod_theirs = lammps_run.result.intruders.at(0);
    const SeriesMean ours = steady(rod_ours);
    const SeriesMean theirs = steady(rod_theirs);
    std::printf("slab bed %d: %d grains, %lld steps of %.3g s\n", b, run.particles,
                static_cast<long long>(run.steps), run.dt_s);
    print_comparison("slab rod drag", ours, "scincus", theirs, "LAMMPS");
    // The error of the difference from the same time windows in both runs (a trend along the
    // travel, common to both engines, inflates each run's own block error but not this one).
    auto fx = [](const IntruderSummary& rod) {
      std::vector<double> v;
      for (const auto& f : rod.forces_n) v.push_back(f.x);
      return v;
    };
    const SeriesMean paired = paired_block_difference(rod_ours.times_s, fx(rod_ours),
                                                      rod_theirs.times_s, fx(rod_theirs), from_s);
    std::printf("slab bed %d: paired difference %.4g +- %.2g N (%.2f +- %.2f %%)\n", b, paired.mean,
                paired.standard_error, 100.0 * paired.mean / std::abs(theirs.mean),
                100.0 * paired.standard_error / std::abs(theirs.mean));
    ASSERT_LT(theirs.mean, 0.0);
    sum_diff += paired.mean;
    sum_var += paired.standard_error * paired.standard_error;
    sum_lammps += theirs.mean;
  }
  const double diff = sum_diff / beds, se = std::sqrt(sum_var) / beds, lammps = sum_lammps / beds;
  std::printf(
      "slab pooled over %d beds: LAMMPS mean %.5g N, difference %.4g +- %.2g N (%.2f +- "
      "%.2f %%)\n",
      beds, lammps, diff, se, 100.0 * diff / std::abs(lammps), 100.0 * se / std::abs(lammps));
  EXPECT_LT(std::abs(diff), 0.05 * std::abs(lammps));
}

// The import writes the drag table fit-forcelaw reads, and a run file.
TEST_F(LammpsDrag, ImportWritesTheDragTableAndARunFile) {
  SCINCUS_REQUIRE_LAMMPS();
  ASSERT_EQ(one_rank_status_, 0);
  const LammpsRun run = read_lammps_run(dir_->path() / "np1");
  const auto csv = dir_->path() / "drag.csv";
  write_lammps_import(run, csv);
  const std::string text = testing::read_file(csv);
  EXPECT_EQ(text.rfind("# units:", 0), 0u) << text;
  EXPECT_NE(text.find("\npsi_deg,f_perp,f_par,depth_m\n90,"), std::string::npos) << text;
  const auto h5 = dir_->path() / "run.h5";
  write_lammps_import(run, h5);
  EXPECT_TRUE(std::filesystem::is_regular_file(h5));
  EXPECT_THROW(write_lammps_import(run, dir_->path() / "run.txt"), core::InputError);
}

}  // namespace
}  // namespace scincus::dem
