// The overlap gate (dem/overlap.hpp, dem/bed.hpp) and the time-step rule for bodies.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/units.hpp"
#include "dem/intruders.hpp"
#include "dem/simulation.hpp"
#include "tests/dem/dem_test_support.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::dem {
namespace {

std::filesystem::path scene_path(const std::string& name) {
  return scincus::testing::source_dir() / "dem" / "scenes" / name;
}

TEST(OverlapHistogram, QuantilesOfAUniformSetAreAnalytic) {
  // Constructed set: δ/r = 0.02 k / N, k = 1..N. The q-quantile (smallest v with ⌈qN⌉ values ≤ v)
  // is 0.02 ⌈qN⌉ / N exactly; the histogram returns the upper edge of its bin, so it lies in
  // [exact, exact + one bin width].
  const int n = 10000;
  OverlapHistogram h;
  for (int k = 1; k <= n; ++k) h.add(0.02 * k / n);
  h.add(0.0);   // not touching: ignored
  h.add(-0.1);  // a gap: ignored
  EXPECT_EQ(h.count(), n);
  EXPECT_EQ(h.max(), 0.02);
  for (const double q : {0.5, 0.9, 0.99, 0.999}) {
    const double exact = 0.02 * std::ceil(q * n) / n;
    EXPECT_GE(h.quantile(q), exact - 1e-15) << q;
    // (+1e-12: a value on a bin edge, 0.02 k / N in floating point, may land in the next bin)
    EXPECT_LE(h.quantile(q), exact + OverlapHistogram::kBinWidth + 1e-12) << q;
  }
  EXPECT_NEAR(h.p99(), 0.0198, OverlapHistogram::kBinWidth + 1e-12);
  EXPECT_EQ(h.quantile(1.0), 0.02);  // capped at the exact maximum
  // 0.0100 .. 0.0200, to within the edge value 0.0100 itself
  EXPECT_NEAR(double(h.count_at_least(0.01)), n / 2 + 1, 1.0);
}

TEST(OverlapHistogram, AgreesWithASortedReferenceAndMerges) {
  // Independent reference: the exact order statistic of the sorted sample (std::nth_element),
  // for a skewed sample (most contacts light, a tail of pinched grains beyond the last bin).
  std::mt19937_64 rng(7);
  std::exponential_distribution<double> light(1.0 / 0.003);
  std::vector<double> values;
  OverlapHistogram a, b;
  for (int i = 0; i < 20000; ++i) {
    const double v = i % 500 == 0 ? 0.3 + 1e-5 * i : light(rng);
    values.push_back(v);
    (i % 2 ? a : b).add(v);
  }
  OverlapHistogram all = a;
  all.merge(b);
  ASSERT_EQ(all.count(), 20000);
  for (const double q : {0.5, 0.99, 0.999}) {
    std::vector<double> sorted = values;
    const std::size_t rank = std::size_t(std::ceil(q * double(sorted.size()))) - 1;
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(rank), sorted.end());
    const double exact = sorted[rank];
    if (exact < OverlapHistogram::kBins * OverlapHistogram::kBinWidth) {
      EXPECT_GE(all.quantile(q), exact) << q;
      EXPECT_LE(all.quantile(q), exact + OverlapHistogram::kBinWidth) << q;
    } else {
      EXPECT_EQ(all.quantile(q), all.max()) << q;  // beyond the bins only the maximum bounds it
    }
  }
  EXPECT_EQ(all.max(), *std::max_element(values.begin(), values.end()));
}

// 100 isolated pairs of 3 mm grains, pair k overlapping by δ/r = 10⁻⁴ k (constructed ground
// truth): the engine's distribution has p99 = 0.0099 and max = 0.01.
Particles constructed_pairs(int pairs, double step) {
  Particles p;
  const double r = 1.5e-3;
  for (int k = 1; k <= pairs; ++k) {
    const double x = 0.005 + 0.009 * (k % 10), y = 0.005 + 0.009 * (k / 10), z = 0.05;
    p.add(x, y, z, r, 0, 2470.0);
    p.add(x + 2.0 * r - step * k * r, y, z, r, 0, 2470.0);
  }
  return p;
}

TEST(OverlapHistogram, EngineCollectsTheConstructedPairOverlaps) {
  const Scene s = testing::glass_scene();
  Engine e = testing::make_engine(s, constructed_pairs(100, 1e-4));
  e.compute_forces();
  OverlapHistogram h;
  e.add_overlaps(h);
  EXPECT_EQ(h.count(), 100);
  EXPECT_NEAR(h.max(), 0.01, 1e-9);
  EXPECT_NEAR(h.p99(), 0.0099, OverlapHistogram::kBinWidth + 1e-9);
  EXPECT_NEAR(e.max_overlap_over_radius(), h.max(), 1e-15);
}

TEST(OverlapGate, BedAtRestIsJudgedByItsPercentileAndRefusedOnlyAboveTheMaximum) {
  const Scene s = testing::glass_scene();
  // 99 light pairs (δ/r = 10⁻⁴ … 99 × 10⁻⁴ scaled to ≤ 0.5 %) and one pinched pair at 3 %:
  // p99 ≤ 1 %, max 3 % < 5 %: accepted, and the distribution is returned.
  Particles p = constructed_pairs(100, 0.5e-4);
  const double r = 1.5e-3;
  p.x.back() = p.x[p.size() - 2] + 2.0 * r - 0.03 * r;
  OverlapHistogram h;
  ASSERT_NO_THROW(h = check_initial_overlaps(p, s, "bed.h5"));
  EXPECT_NEAR(h.max(), 0.03, 1e-9);
  EXPECT_LE(h.p99(), 0.01);
  // The same pinched pair at 6 %: above run.max_initial_overlap = 5 %: refused, naming it.
  p.x.back() = p.x[p.size() - 2] + 2.0 * r - 0.06 * r;
  try {
    check_initial_overlaps(p, s, "bed.h5");
    FAIL() << "6 % accepted";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "bed.h5");
    // (δ/r = 0.06 up to the rounding of the constructed positions: 0.0599999…)
    EXPECT_NE(e.value().find("99th percentile 0.005"), std::string::npos) << e.value();
    EXPECT_NE(e.value().find("the largest 0.0599999"), std::string::npos) << e.value();
    EXPECT_NE(e.expected().find("run.max_initial_overlap"), std::string::npos) << e.expected();
  }
  // … unless the scene raises the limit.
  Scene lenient = s;
  lenient.run.max_initial_overlap = 0.1;
  EXPECT_NO_THROW(check_initial_overlaps(p, lenient, "bed.h5"));
  // Every pair at 1.5 %: the maximum is below 5 %, but the percentile is not: refused.
  Particles loaded = constructed_pairs(100, 0.0);
  for (std::size_t i = 1; i < loaded.size(); i += 2)
    loaded.x[i] = loaded.x[i - 1] + 2.0 * r - 0.015 * r;
  EXPECT_THROW(check_initial_overlaps(loaded, s, "bed.h5"), core::InputError);
}

TEST(TimeStep, AFastBodyShortensTheStepAndASlowOneDoesNot) {
  // Closed form (Hertz, F = k δ^{3/2}): t_c = 2 δ_max / v · B(2/5, 1/2)/(5/2), δ_max =
  // (5 m v² / 4k)^{2/5}; written out here rather than through dem/contact.cpp.
  auto t_c = [](double m, double k, double v) {
    const double b = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
    return 2.0 * std::pow(5.0 * m * v * v / (4.0 * k), 0.4) / v * b / 2.5;
  };
  Scene s = testing::glass_scene();
  const double m = 2470.0 * 4.0 / 3.0 * core::kPi * std::pow(1.5e-3, 3);
  const double grain_pair = t_c(0.5 * m, 2e6, 1.0);
  EXPECT_NEAR(scene_collision_time(s) / grain_pair, 1.0, 1e-12);
  EXPECT_FALSE(scene_body_collision_time(s).has_value());
  s.intruders.push_back(IntruderSettings{});
  s.intruders[0].speed_m_s = 0.2;  // grain–body: twice the mass, 1.2 m/s: longer; grains decide
  EXPECT_NEAR(*scene_body_collision_time(s) / t_c(m, 2e6, 1.2), 1.0, 1e-12);
  EXPECT_NEAR(scene_collision_time(s) / grain_pair, 1.0, 1e-12);
  s.intruders[0].speed_m_s = 8.0;  // 9 m/s against the body: (2)^{2/5} 9^{-1/5} < 1: body decides
  EXPECT_NEAR(scene_collision_time(s) / t_c(m, 2e6, 9.0), 1.0, 1e-12);
  EXPECT_NEAR(scene_time_step(s) / (0.05 * t_c(m, 2e6, 9.0)), 1.0, 1e-12);
}

TEST(TimeStep, StraightSwimmerMovesAtMostAtTheWaveSpeed) {
  // A straight body (A/λ = 0) has no shape motion: its surface speed bound is λ f = L f / ξ.
  Scene s = load_scene(scene_path("tiny_sandfish.toml"));
  s.swimmer->a_over_lambda = 0.0;
  EXPECT_NEAR(scene_body_speed(s), s.swimmer->length_m / s.swimmer->xi * s.swimmer->f_hz, 1e-9);
  // With the wave on, the corners move faster than the wave, by less than the largest lateral
  // speed of the undulation 2π f A (A ≤ 0.2 λ) plus the segment rotation's corner speed.
  const Scene waving = load_scene(scene_path("tiny_sandfish.toml"));
  EXPECT_GT(scene_body_speed(waving), scene_body_speed(s));
}

// The shipped tiny swimmer scenes pass the overlap gate during the run (p99 ≤ 1 % of a radius
// over grain pairs, walls and body contacts), and report the maximum.
TEST(OverlapGate, TinySandfishPassesDuringTheRun) {
  const Scene s = load_scene(scene_path("tiny_sandfish.toml"));
  RunOptions options;
  options.threads = 1;
  const RunResult r = run_scene(s, options);
  std::printf("tiny_sandfish: overlap/r p99 %.4f, max %.4f; at rest p99 %.4f, max %.4f\n",
              r.overlap_p99_over_radius, r.max_overlap_over_radius,
              r.initial_overlap_p99_over_radius, r.initial_max_overlap_over_radius);
  EXPECT_LE(r.overlap_p99_over_radius, 0.01);
  EXPECT_LE(r.initial_overlap_p99_over_radius, 0.01);
  EXPECT_TRUE(r.overlap_p99_within_limit);
  EXPECT_EQ(r.termination, core::Termination::converged);
  EXPECT_GE(r.max_overlap_over_radius, r.overlap_p99_over_radius);
}

// A run whose contacts exceed the configured limit completes but says so: poor_fit, with the
// measured p99 and the limit in the message. The limit is put between the bed's p99 at rest (which
// must pass, or the bed is refused) and the run's, measured first with a coarse step that lets the
// body press the grains harder.
TEST(OverlapGate, ARunAboveTheLimitIsAPoorFitWithTheNumbersInItsMessage) {
  Scene s = load_scene(scene_path("tiny_sandfish.toml"));
  s.run.duration_s = std::min(s.run.duration_s, 0.05);
  s.run.dt_fraction = 0.25;
  RunOptions options;
  options.threads = 1;
  const RunResult first = run_scene(s, options);
  ASSERT_GT(first.overlap_p99_over_radius, first.initial_overlap_p99_over_radius);
  s.run.overlap_p99_limit =
      0.5 * (first.overlap_p99_over_radius + first.initial_overlap_p99_over_radius);
  const RunResult r = run_scene(s, options);
  EXPECT_FALSE(r.overlap_p99_within_limit);
  EXPECT_EQ(r.termination, core::Termination::poor_fit);
  EXPECT_NE(r.message.find("run.overlap_p99_limit"), std::string::npos) << r.message;
  EXPECT_EQ(first.termination, core::Termination::converged) << first.message;
}

}  // namespace
}  // namespace scincus::dem
