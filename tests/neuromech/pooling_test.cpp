// Pooling across trials and animals: mean of animal means, SD across animals.
#include "neuromech/pooling.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace scincus::neuromech {
namespace {

core::PhaseLagRow row(double s_svl, double mean, int n) {
  core::PhaseLagRow r;
  r.s_svl = s_svl;
  r.measured_mean = mean;
  r.n_cycles = n;
  return r;
}

TEST(Pooling, EachAnimalCountsOnce) {
  // Constructed: animal A swims two trials (0.10, 0.20 → animal mean 0.15), animal B one (0.30).
  // Mean of animal means 0.225; SD across animals |0.30 − 0.15| / √2. A plain mean of the three
  // trials (0.2) would weight A twice.
  std::vector<TrialLags> trials = {
      {"A", "1", {row(0.5, 0.10, 4), row(0.7, 0.0, 3)}},
      {"A", "2", {row(0.5, 0.20, 5)}},
      {"B", "1", {row(0.502, 0.30, 6)}},
  };
  const auto pooled = pool_phase_lags(trials);
  ASSERT_EQ(pooled.size(), 2u);
  EXPECT_NEAR(pooled[0].s_svl, 0.5, 1e-12);
  // Circular means of nearby phases equal arithmetic means to O(spread³).
  EXPECT_NEAR(pooled[0].mean, 0.225, 2e-3);
  EXPECT_NEAR(pooled[0].sd_across_animals, 0.15 / std::sqrt(2.0), 2e-3);
  EXPECT_EQ(pooled[0].n_animals, 2);
  EXPECT_EQ(pooled[0].n_trials, 3);
  EXPECT_EQ(pooled[0].n_cycles, 15);
  EXPECT_EQ(pooled[1].n_animals, 1);
  EXPECT_TRUE(std::isnan(pooled[1].sd_across_animals));
}

TEST(Pooling, AnimalMeansAcrossTheWrap) {
  // Constructed: animal means 0.48 and −0.48 are 0.04 apart on the circle; pooled mean ±0.5.
  std::vector<TrialLags> trials = {{"A", "1", {row(0.3, 0.48, 4)}},
                                   {"B", "1", {row(0.3, -0.48, 4)}}};
  const auto pooled = pool_phase_lags(trials);
  ASSERT_EQ(pooled.size(), 1u);
  EXPECT_NEAR(std::abs(pooled[0].mean), 0.5, 1e-12);
  EXPECT_NEAR(pooled[0].sd_across_animals, 0.02 * std::sqrt(2.0), 1e-9);
}

}  // namespace
}  // namespace scincus::neuromech
