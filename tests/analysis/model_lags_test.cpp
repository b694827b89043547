// analysis::periodic_part against a field the test constructs: a known periodic torque (two
// harmonics, a phase that travels along the body) buried in white noise of half its amplitude and
// a non-harmonic 37 Hz tone of 0.8 of it, sampled over whole cycles. Then the predicted onsets from
// the noisy field and from its periodic part, against the onsets of the noise-free field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "analysis/model_lags.hpp"
#include "core/body_wave.hpp"
#include "core/error.hpp"
#include "core/units.hpp"

namespace scincus::analysis {
namespace {

constexpr double kF = 2.0, kLength = 0.12;

// τ(s,t) = sin(2π(f t − s/L − δ_c)) + 0.3 cos(4π(f t − s/L − δ_c)) (+ noise and a tone when
// noisy), δ_c = shifts[c] in cycle c (the last shift for any later cycle; none: 0).
core::Field torque(double cycles, bool noisy, unsigned seed = 3,
                   const std::vector<double>& shifts = {}) {
  core::Field field;
  field.name = "torque";
  field.units = "N m";
  const int positions = 21, samples = int(std::lround(cycles * 250));
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (int j = 0; j < positions; ++j) field.positions_s_m.push_back(kLength * j / (positions - 1));
  for (int i = 0; i < samples; ++i) field.times_s.push_back(i / (250.0 * kF));
  field.values.resize(samples, positions);
  for (int i = 0; i < samples; ++i) {
    for (int j = 0; j < positions; ++j) {
      const int c = std::min(int(shifts.size()) - 1, int(field.times_s[std::size_t(i)] * kF));
      const double shift = shifts.empty() ? 0.0 : shifts[std::size_t(c)];
      const double u = core::kTwoPi * (kF * field.times_s[std::size_t(i)] -
                                       field.positions_s_m[std::size_t(j)] / kLength - shift);
      double v = std::sin(u) + 0.3 * std::cos(2 * u);
      if (noisy)
        v += noise(rng) + 0.8 * std::sin(core::kTwoPi * 37.0 * field.times_s[std::size_t(i)]);
      field.values(i, j) = v;
    }
  }
  return field;
}

// The model body driven as the torque above, with the curve at 0.3, 0.5 and 0.7 L.
ModelLagInput three_positions() {
  ModelLagInput where;
  where.animal_length_m = kLength;
  where.svl_m = 0.6 * kLength;
  where.phase.bootstrap_resamples = 0;
  for (double s : {0.3, 0.5, 0.7}) where.curve_positions_model_m.push_back(s * kLength);
  return where;
}

TEST(PeriodicPart, RecoversTheConstructedTorqueFromNoiseAndATone) {
  const double cycles = 6.0;
  const auto clean = torque(cycles, false);
  const auto averaged = periodic_part(torque(cycles, true), kF);
  // Residual noise of a 7-coefficient fit to 1500 samples of SD 0.5: about 0.5 √(7/1500) = 0.034;
  // the 37 Hz tone is not a harmonic of 2 Hz and averages out over whole cycles.
  const double rms =
      std::sqrt((averaged.values - clean.values).squaredNorm() / double(clean.values.size()));
  EXPECT_LT(rms, 0.07);
  EXPECT_GT(rms, 0.005);  // not the clean field by accident

  // Onsets: the noisy field's sign flickers; its periodic part gives the clean onsets.
  const core::BodyWave model(kLength, 0.2, 1.0, kF);
  const ModelLagInput where = three_positions();
  const auto truth = predict_lags_from_model(clean, model, where).along_body;
  const auto raw = predict_lags_from_model(torque(cycles, true), model, where).along_body;
  const auto smooth = predict_lags_from_model(averaged, model, where).along_body;
  ASSERT_EQ(truth.size(), 3u);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    ASSERT_GT(truth[k].onset_lag.n, 0);
    EXPECT_GT(raw[k].cycles.size(), 2 * truth[k].cycles.size()) << "the noise should flicker";
    EXPECT_EQ(smooth[k].cycles.size(), truth[k].cycles.size());
    // The onset moves by the curve's error over its slope: 0.034 / 2π ≈ 0.005 cycles (1 SE).
    EXPECT_NEAR(smooth[k].onset_lag.mean, truth[k].onset_lag.mean, 0.02) << "position " << k;
  }
}

TEST(TimeWindow, KeepsTheRowsFromT0UpToButNotIncludingT1) {
  const auto field = torque(1.0, false);  // 250 samples, 2 ms apart
  const double dt = field.times_s[1];
  const auto window = time_window(field, 10 * dt, 20 * dt);
  ASSERT_EQ(window.time_count(), 10);
  EXPECT_EQ(window.times_s.front(), field.times_s[10]);
  EXPECT_EQ(window.values.row(9), field.values.row(19));
  EXPECT_EQ(time_window(field, 240 * dt).time_count(), 10);  // to the end
  EXPECT_EQ(time_window(field, 1.0, 2.0).time_count(), 0);   // after the record
}

// cycle_spread against lags the test sets: cycle c of a clean travelling torque is shifted by a
// known δ_c cycles, so each cycle's own onset moves by δ_c and the SE over cycles is the spread of
// the δ_c over √cycles; unshifted cycles give an SE of zero, and one cycle gives none.
TEST(CycleSpread, IsTheSpreadOfTheCyclesOwnLagsOverRootCycles) {
  const std::vector<double> shifts = {0.02, -0.02, 0.01, -0.01, 0.0, 0.0};
  auto shifted = [](const std::vector<double>& by) {
    return torque(double(by.size()), false, 3, by);
  };
  const core::BodyWave model(kLength, 0.2, 1.0, kF);
  ModelLagInput where = three_positions();
  where.electrodes = {{0, "e0", 0.5, 0.4 * kLength, core::Side::left}};

  const auto spread = cycle_spread(shifted(shifts), model, where);
  EXPECT_EQ(spread.cycles, 6);
  ASSERT_EQ(spread.along_body_se.size(), 3u);
  ASSERT_EQ(spread.at_electrodes_se.size(), 1u);
  // Each cycle's lag is its unshifted lag plus δ_c: the circular SD of the δ_c, over √6.
  const double expected = neuromech::circular_stats(shifts).sd / std::sqrt(6.0);
  for (double se : spread.along_body_se) EXPECT_NEAR(se, expected, 0.1 * expected);
  EXPECT_NEAR(spread.at_electrodes_se[0], expected, 0.1 * expected);
  EXPECT_NEAR(spread.largest_along_body(), expected, 0.1 * expected);

  const auto steady = cycle_spread(shifted(std::vector<double>(6, 0.0)), model, where);
  for (double se : steady.along_body_se) EXPECT_LT(se, 1e-6);
  const auto one = cycle_spread(shifted({0.0}), model, where);
  EXPECT_EQ(one.cycles, 1);
  for (double se : one.along_body_se) EXPECT_TRUE(std::isnan(se));
  EXPECT_TRUE(std::isnan(one.largest_along_body()));
}

TEST(PeriodicPart, ARecordShorterThanACycleIsRefused) {
  EXPECT_THROW(periodic_part(torque(0.8, false), kF), core::InputError);
  EXPECT_NO_THROW(periodic_part(torque(1.0, false), kF));
  EXPECT_THROW(periodic_part(torque(1.0, false), kF, 0), core::InputError);
}

}  // namespace
}  // namespace scincus::analysis
