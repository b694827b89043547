// The edge estimator's parts on constructed signals whose change point is known by construction
// (emg/edge_refinement.hpp): the variance change point's likelihood, the one-sided passes' lack of
// a precursor, and the rise fit through the causal pass.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "emg/edge_refinement.hpp"
#include "emg/filters.hpp"

namespace scincus::emg {
namespace {

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// White noise of variance 1 before sample 200 and 4 after (a weak burst, 6 dB): the estimate must
// be unbiased. Without the active side's "+1" per sample in the likelihood, every rest sample
// moved to the active side gains ½ and at this ratio the change point runs to the window's start.
TEST(VarianceChangePoint, UnbiasedOnAWeakStep) {
  std::mt19937_64 engine(3);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> errors;
  int at_bound = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> x(400);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = gauss(engine) * (i < 200 ? 1.0 : 2.0);
    bool bound = false;
    const std::size_t k = variance_change_point(x, 1.0, true, bound);
    ASSERT_NE(k, no_change_point);
    at_bound += bound;
    errors.push_back(double(k) - 200.0);
  }
  EXPECT_LE(std::abs(median(errors)), 2.0);
  std::vector<double> absolute(errors.size());
  std::transform(errors.begin(), errors.end(), absolute.begin(),
                 [](double e) { return std::abs(e); });
  EXPECT_LE(median(absolute), 6.0);
  EXPECT_LE(at_bound, 4);
}

// The blocked search (every 5th candidate, then each sample within 5 of the best) finds the
// exhaustive search's maximum on nearly every record: the likelihood is smooth on that scale.
TEST(VarianceChangePoint, BlockedSearchFindsTheExhaustiveMaximum) {
  std::mt19937_64 engine(8);
  std::normal_distribution<double> gauss(0.0, 1.0);
  int same = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> x(400);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = gauss(engine) * (i < 200 ? 1.0 : 2.5);
    bool bound_1 = false, bound_5 = false;
    same += variance_change_point(x, 1.0, true, bound_1) ==
            variance_change_point(x, 1.0, true, bound_5, 5);
  }
  EXPECT_GE(same, 190);
}

// The same step mirrored (an offset): the last active sample is found, not one past the rest.
TEST(VarianceChangePoint, OffsetIsTheMirrorImage) {
  std::mt19937_64 engine(4);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> errors;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> x(400);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = gauss(engine) * (i < 250 ? 3.0 : 1.0);
    bool bound = false;
    errors.push_back(double(variance_change_point(x, 1.0, false, bound)) - 250.0);
  }
  EXPECT_LE(std::abs(median(errors)), 1.0);
}

// A burst in silence: the causal pass is exactly zero before it, the anti-causal pass exactly zero
// after it, while the zero-phase filter reaches ahead of it (the precursor that pulled onsets
// early). Inside the stretch the causal pass equals filtering the whole record.
TEST(OneSidedPass, NoPrecursorAndEqualToTheWholeRecordsPass) {
  const double fs = 4000.0;
  const Sos band = butterworth(FilterKind::bandpass, 4, 20, 450, fs);
  std::mt19937_64 engine(5);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> x(4000, 0.0);
  for (std::size_t i = 2000; i < 2400; ++i) x[i] = gauss(engine);
  const std::size_t lead = std::size_t(settling_samples(band, 1e-2));
  std::vector<double> causal, anticausal;
  one_sided_pass(x, 1800, 2100, band, lead, PassDirection::causal, causal);
  one_sided_pass(x, 2300, 2600, band, lead, PassDirection::anticausal, anticausal);
  for (std::size_t i = 0; i < 200; ++i) EXPECT_EQ(causal[i], 0.0) << i;        // 1800..1999
  for (std::size_t i = 100; i < 300; ++i) EXPECT_EQ(anticausal[i], 0.0) << i;  // 2400..2599
  std::vector<double> zero_phase = x;
  sosfiltfilt(band, zero_phase, settling_samples(band), Padding::even);
  double ahead = 0.0, inside = 0.0;
  for (std::size_t i = 1980; i < 2000; ++i) ahead += zero_phase[i] * zero_phase[i];
  for (std::size_t i = 2000; i < 2400; ++i) inside += zero_phase[i] * zero_phase[i];
  EXPECT_GT(ahead / 20.0, 1e-3 * inside / 400.0);  // ≥ −30 dB of the burst in the 5 ms before it
  std::vector<double> whole = x;
  sosfilt(band, whole);
  for (std::size_t i = 0; i < causal.size(); ++i) EXPECT_NEAR(causal[i], whole[1800 + i], 1e-12);
}

// White noise (variance 1) whose burst amplitude rises linearly from zero over 40 samples (10 ms
// at 4 kHz) to 10 (20 dB), through the causal band-pass: the rise fit finds the rise's first
// sample, where the step estimate sits well inside the rise.
TEST(RampStart, FindsTheStartOfALinearRise) {
  const double fs = 4000.0;
  const Sos band = butterworth(FilterKind::bandpass, 4, 20, 450, fs);
  const RiseModel model = make_rise_model(band, fs);
  const std::size_t lead = std::size_t(settling_samples(band, 1e-2));
  std::mt19937_64 engine(6);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> rest(20000);
  for (double& v : rest) v = gauss(engine);
  sosfilt(band, rest);
  double sigma0_sq = 0.0;
  for (std::size_t i = 2000; i < rest.size(); ++i) sigma0_sq += rest[i] * rest[i];
  sigma0_sq /= double(rest.size() - 2000);
  std::vector<double> ramp_errors, step_errors;
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<double> x(3000);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double amplitude = i < 2000 ? 0.0 : std::min(1.0, double(i - 2000) / 40.0) * 10.0;
      x[i] = gauss(engine) * std::sqrt(1.0 + amplitude * amplitude);
    }
    std::vector<double> window;
    one_sided_pass(x, 1840, 2160, band, lead, PassDirection::causal, window);
    bool bound = false;
    const std::size_t step = variance_change_point(window, sigma0_sq, true, bound);
    ASSERT_NE(step, no_change_point);
    step_errors.push_back(double(step) - 160.0);
    ramp_errors.push_back(double(ramp_start(window, sigma0_sq, true, step, model)) - 160.0);
  }
  EXPECT_GE(median(step_errors), 6.0);  // the step model lands inside the rise
  EXPECT_LE(std::abs(median(ramp_errors)), 2.0);
}

}  // namespace
}  // namespace scincus::emg
