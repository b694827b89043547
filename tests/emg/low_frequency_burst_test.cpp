// The second hearing for candidates the ECG rule rejects (emg/low_frequency_burst.hpp), on
// constructed signals whose truth the test knows: a burst whose carrier lies below 100 Hz, an
// ECG beat, and stretches of a coloured rest.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "emg/bursts.hpp"
#include "emg/highband_power.hpp"
#include "emg/long_window_energy.hpp"
#include "emg/low_frequency_burst.hpp"

namespace scincus::emg {
namespace {

constexpr double kFs = 4000.0;
constexpr std::size_t kRestEnd = 4000;  // the first second is rest

// White noise of unit variance plus, with `colour`, an AR(1) share (pole 0.95) of that power.
std::vector<double> baseline(std::size_t n, double colour, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> x(n);
  double ar = 0.0;
  const double gain = std::sqrt(colour * (1 - 0.95 * 0.95));
  for (auto& v : x) {
    ar = 0.95 * ar + gain * gauss(rng);
    v = std::sqrt(1.0 - colour) * gauss(rng) + ar;
  }
  return x;
}

// White noise through a two-pole resonator at f0 (radius 0.88, as broad as the independent
// construction's), scaled to unit power: a carrier whose power lies mostly below 100 Hz for f0 = 70
// Hz.
std::vector<double> resonator_carrier(std::size_t n, double f0, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double r = 0.88, c = 2 * r * std::cos(2 * std::numbers::pi * f0 / kFs);
  std::vector<double> y(n + 2000, 0.0);
  for (std::size_t i = 2; i < y.size(); ++i) y[i] = c * y[i - 1] - r * r * y[i - 2] + gauss(rng);
  std::vector<double> out(y.end() - std::ptrdiff_t(n), y.end());
  double power = 0.0;
  for (double v : out) power += v * v;
  for (double& v : out) v /= std::sqrt(power / double(n));
  return out;
}

double mean_square(const std::vector<double>& x, std::size_t from, std::size_t to) {
  double s = 0.0;
  for (std::size_t i = from; i < to; ++i) s += x[i] * x[i];
  return s / double(to - from);
}

// The mean squares of disjoint stretches of `length` samples from `from` on, with their mean and
// SD: the reference spread, measured.
struct Stretches {
  std::vector<double> mean_squares;
  double mean = 0.0, sd = 0.0;
};
Stretches disjoint_stretches(const std::vector<double>& x, std::size_t from, std::size_t length) {
  Stretches out;
  for (std::size_t i = from; i + length <= x.size(); i += length)
    out.mean_squares.push_back(mean_square(x, i, i + length));
  for (double v : out.mean_squares) out.mean += v;
  out.mean /= double(out.mean_squares.size());
  double ss = 0.0;
  for (double v : out.mean_squares) ss += (v - out.mean) * (v - out.mean);
  out.sd = std::sqrt(ss / double(out.mean_squares.size() - 1));
  return out;
}

struct Channel {
  std::vector<double> filtered;
  double level = 0.0;  // the long window's where no burst is
};
Channel filtered_channel(std::vector<double> x) {
  Channel c;
  c.filtered = std::move(x);
  filter_channel(c.filtered, kFs, BurstOptions{});
  c.level = LongWindowEnergy(c.filtered, 0, kRestEnd, 320, 4.0, {}, 200).level();
  return c;
}

// The power above spike_reject_hz over the rest's: what the ECG rule compares with 2.
double ecg_rule_ratio(const std::vector<double>& filtered, const Interval& iv) {
  const Sos highpass = butterworth(FilterKind::highpass, 8, 100.0, 0, kFs, "spike_reject_hz");
  const auto lead = std::size_t(settling_samples(highpass));
  return highband_power(filtered, iv.onset, iv.offset, highpass, lead) /
         highband_power(filtered, 0, kRestEnd, highpass, lead);
}

// Truth: a 150 ms burst of a 70 Hz resonator carrier on a white baseline, at 0.5 and 0.3 of the
// baseline's full-band power (2.9× and 2.1× its in-band level). The ECG rule rejects both (under
// 2× above 100 Hz); the test accepts them. At a tenth of that power (1.3× in-band) the burst does
// not stand out over 150 ms and is refused.
TEST(LowFrequencyBurstTest, AcceptsALowFrequencyBurstTheEcgRuleRejects) {
  const std::size_t n = std::size_t(10 * kFs);
  const Interval burst{20000, 20600};
  for (const double power : {0.5, 0.3, 0.1}) {
    auto x = baseline(n, 0.0, 3);
    const auto carrier = resonator_carrier(burst.offset - burst.onset, 70.0, 4);
    for (std::size_t i = burst.onset; i < burst.offset; ++i)
      x[i] += std::sqrt(power) * carrier[i - burst.onset];
    const Channel c = filtered_channel(x);
    const LowFrequencyBurstTest test(c.filtered, 0, kRestEnd, c.level, kFs, BurstOptions{});
    std::printf("[ 70 Hz burst, %.1fx power ] in-band %.2fx the level, ECG rule ratio %.2f\n",
                power, mean_square(c.filtered, burst.onset, burst.offset) / c.level,
                ecg_rule_ratio(c.filtered, burst));
    EXPECT_LT(ecg_rule_ratio(c.filtered, burst), 2.0) << power;
    EXPECT_EQ(test.accepts(c.filtered, burst), power > 0.2) << power;
  }
}

// Truth: an ECG-like beat (QRS as a biphasic Gaussian, σ 5 ms, 10× the noise SD) on a white
// baseline, judged over the 80 ms around it. It stands far above the level in-band; the shape
// test refuses it (a QRS puts a few per cent of its power above 100 Hz).
TEST(LowFrequencyBurstTest, RefusesAnEcgBeat) {
  const std::size_t n = std::size_t(10 * kFs);
  auto x = baseline(n, 0.0, 5);
  const double centre = 20000, sigma = 0.0025 * kFs;
  for (std::size_t i = 19600; i < 20400; ++i) {
    const double u = (double(i) - centre) / sigma;
    x[i] += 15.0 * (std::exp(-0.5 * u * u) - 0.6 * std::exp(-0.5 * (u - 2) * (u - 2)));
  }
  const Channel c = filtered_channel(x);
  const Interval beat{19840, 20160};
  EXPECT_GT(mean_square(c.filtered, beat.onset, beat.offset), 3.0 * c.level);
  const LowFrequencyBurstTest test(c.filtered, 0, kRestEnd, c.level, kFs, BurstOptions{});
  EXPECT_FALSE(test.accepts(c.filtered, beat));
}

// Truth: 60 s of rest only, 80 % of its power in the AR(1) share, whose in-band part lies at
// 20–80 Hz with few degrees of freedom. Every stretch of 40, 80, 160 and 320 ms every 20 ms
// (about 12 000) is judged: at most two may pass. A Gaussian tail on the in-band test instead of
// the chi-square passes many more of the same stretches on their in-band power (counted and
// printed here, asserted larger).
TEST(LowFrequencyBurstTest, RefusesStretchesOfAColouredRest) {
  const std::size_t n = std::size_t(60 * kFs);
  const Channel c = filtered_channel(baseline(n, 0.8, 7));
  const LowFrequencyBurstTest test(c.filtered, 0, kRestEnd, c.level, kFs, BurstOptions{});
  // The Gaussian-tail counterpart of step 1: mean + 4 SD of disjoint stretches of the same length
  // (measured here, not the product's formula).
  int judged = 0, accepted = 0, above_gaussian = 0;
  for (const std::size_t length : {160u, 320u, 640u, 1280u}) {
    const Stretches disjoint = disjoint_stretches(c.filtered, 0, length);
    for (std::size_t i = kRestEnd; i + length <= n; i += 80) {
      const Interval stretch{i, i + length};
      ++judged;
      accepted += test.accepts(c.filtered, stretch);
      above_gaussian += mean_square(c.filtered, i, i + length) >= disjoint.mean + 4.0 * disjoint.sd;
    }
  }
  std::printf("[ coloured rest ] %d stretches: %d accepted; %d above mean + 4 SD in-band\n", judged,
              accepted, above_gaussian);
  EXPECT_GT(judged, 10000);
  EXPECT_LE(accepted, 2);
  EXPECT_GT(above_gaussian, accepted);
}

// Step 1's calibration against the truth of the noise it models: at h = 2 (normal tail 2.28 %),
// the share of disjoint stretches of a coloured rest whose in-band mean square passes
// in_band_threshold must be near 2.28 % at every length. A Gaussian tail on the same stretches,
// mean + 2 SD of their own mean squares (measured here), passes more: the chi-square of few
// degrees of freedom has the longer right tail.
TEST(LowFrequencyBurstTest, InBandThresholdHasTheNominalTailOnAColouredRest) {
  const std::size_t n = std::size_t(240 * kFs);
  const Channel c = filtered_channel(baseline(n, 0.8, 9));
  BurstOptions options;
  options.h = 2.0;
  const LowFrequencyBurstTest test(c.filtered, 0, kRestEnd, c.level, kFs, options);
  for (const std::size_t length : {160u, 640u}) {
    const Stretches disjoint = disjoint_stretches(c.filtered, kRestEnd, length);
    const std::vector<double>& ms = disjoint.mean_squares;
    int chi_square = 0, gaussian = 0;
    for (double v : ms) {
      chi_square += v >= test.in_band_threshold(double(length));
      gaussian += v >= disjoint.mean + 2.0 * disjoint.sd;
    }
    const double share = double(chi_square) / double(ms.size());
    std::printf(
        "[ coloured rest, %zu ms ] %zu stretches: %.2f %% pass the chi-square bar, %.2f %% "
        "a Gaussian one (nominal 2.28 %%)\n",
        length / 4, ms.size(), 100.0 * share, 100.0 * gaussian / double(ms.size()));
    EXPECT_GT(share, 0.6 * 0.0228) << length;
    EXPECT_LT(share, 1.5 * 0.0228) << length;
    EXPECT_GT(gaussian, chi_square) << length;
  }
}

}  // namespace
}  // namespace scincus::emg
