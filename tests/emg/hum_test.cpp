// Mains hum: detection per channel, removal by fitted sinusoids, and what removal does to onsets.
// References: constructed records whose hum and noise are known sample by sample, and the
// independent generator (tests/emg/independent_emg.hpp) with and without its hum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "emg/bursts.hpp"
#include "emg/hum.hpp"
#include "tests/emg/independent_emg.hpp"

namespace scincus::emg {
namespace {

using testing::IndependentEmgOptions;
using testing::make_independent_emg;

// Constructed: white noise (SD 1) plus 30x hum at 50.04 Hz with a 3rd harmonic at 12x, amplitude
// ramping by 20 % over the record. After subtraction what is left besides the known noise must be
// far below the noise: the fit's own error is ≈ 2σ/√(Σw) ≈ 0.02 per coefficient for 2 s blocks at
// 4 kHz, so 0.1 bounds three lines with margin while the hum was 30.
TEST(Hum, SubtractionLeavesLessThanATenthOfTheNoise) {
  constexpr double pi = std::numbers::pi;
  const double fs = 4000;
  const std::size_t n = 40000;
  std::mt19937_64 engine(5);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> noise(n), x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = double(i) / fs;
    const double a = 1.0 + 0.2 * t / 10.0;
    noise[i] = gauss(engine);
    x[i] = noise[i] + a * (30.0 * std::sin(2 * pi * 50.04 * t + 0.7) +
                           12.0 * std::sin(2 * pi * 150.12 * t + 2.0));
  }
  HumOptions options;
  HumReport report = detect_hum(x, fs, options);
  ASSERT_TRUE(report.checked);
  ASSERT_TRUE(report.hum_hz.has_value());
  EXPECT_EQ(*report.hum_hz, 50.0);
  ASSERT_GE(report.lines.size(), 2u);
  EXPECT_EQ(report.lines[0].harmonic, 1);
  EXPECT_TRUE(std::any_of(report.lines.begin(), report.lines.end(),
                          [](const HumLine& l) { return l.harmonic == 3; }));
  subtract_hum(x, fs, options, report);
  EXPECT_TRUE(report.removed);
  EXPECT_NEAR(*report.hum_hz, 50.04, 0.005);  // refined from the block-to-block phase advance
  double residual = 0.0;
  for (std::size_t i = 0; i < n; ++i) residual += (x[i] - noise[i]) * (x[i] - noise[i]);
  EXPECT_LT(std::sqrt(residual / double(n)), 0.1);
  // RMS of 30 and 12 amplitude sines at a mean gain of 1.1: sqrt((30² + 12²)/2)·1.1 ≈ 25.1.
  EXPECT_NEAR(report.amplitude_rms, 25.1, 0.5);
}

// Independent generator, 50 Hz at 4 kHz and 60 Hz at 2 kHz, with DC, drift, ECG and bursts: every
// channel finds the right family and takes it out; without hum no channel reports any (a false
// line would be a sinusoid subtracted from clean EMG); mains none examines nothing.
TEST(Hum, FoundPerChannelOnlyWhereThereIsHum) {
  for (const double hum_hz : {50.0, 60.0}) {
    IndependentEmgOptions o;
    o.seed = hum_hz == 50.0 ? 11u : 12u;
    o.fs_hz = hum_hz == 50.0 ? 4000.0 : 2000.0;
    o.duration_s = 10.0;
    o.channels = 4;
    o.hum_hz = hum_hz;
    const auto with_hum = make_independent_emg(o);
    BurstOptions options;
    for (const auto& channel : analyze_emg(with_hum.recording, options).channels) {
      ASSERT_TRUE(channel.hum.hum_hz.has_value()) << channel.name << " " << hum_hz;
      EXPECT_NEAR(*channel.hum.hum_hz, hum_hz, 0.06) << channel.name;  // drawn within ±0.05 Hz
      EXPECT_TRUE(channel.hum.removed);
      EXPECT_FALSE(channel.hum.forced);
      EXPECT_GT(channel.hum.amplitude_rms, 1.0);  // 3x noise SD fundamental: ≈ 2.5 RMS in all
    }
    o.hum_sd = 0.0;
    const auto clean = make_independent_emg(o);
    for (const auto& channel : analyze_emg(clean.recording, options).channels) {
      EXPECT_TRUE(channel.hum.checked);
      EXPECT_FALSE(channel.hum.hum_hz.has_value())
          << channel.name << ": ratio " << channel.hum.line_ratio;
      EXPECT_FALSE(channel.hum.removed);
    }
    options.notch = Mains::none;
    for (const auto& channel : analyze_emg(with_hum.recording, options).channels) {
      EXPECT_FALSE(channel.hum.checked);
      EXPECT_FALSE(channel.hum.removed);
    }
    options.notch = hum_hz == 50.0 ? Mains::hz50 : Mains::hz60;  // forced: removed even if clean
    for (const auto& channel : analyze_emg(clean.recording, options).channels) {
      EXPECT_TRUE(channel.hum.forced);
      EXPECT_TRUE(channel.hum.removed);
    }
  }
}

// Independent generator, the same record with and without hum (3x the noise SD plus harmonics):
// removal must leave the onsets where they are without hum. Bounds: the median shift within
// 0.5 ms (the refined onset's own scatter at 10 dB is ≈ 2 ms), 90 % within 5 ms, and subtraction
// no worse than the notch method at either (the alternative it replaced as the default).
TEST(Hum, RemovalDoesNotMoveOnsets) {
  IndependentEmgOptions o;
  o.seed = 21;
  o.duration_s = 20.0;
  o.channels = 4;
  const auto hum = make_independent_emg(o);
  o.hum_sd = 0.0;
  const auto clean = make_independent_emg(o);
  ASSERT_EQ(hum.truth.size(), clean.truth.size());
  const auto without = analyze_emg(clean.recording, BurstOptions{}).bursts();
  auto shifts_of = [&](HumMethod method) {
    BurstOptions options;
    options.hum_method = method;
    const auto with = analyze_emg(hum.recording, options).bursts();
    std::vector<double> shifts;
    for (const auto& a : without) {
      double best = 1e9;
      for (const auto& b : with) {
        if (b.channel == a.channel) best = std::min(best, std::abs(b.onset_s - a.onset_s));
      }
      shifts.push_back(best);
    }
    std::sort(shifts.begin(), shifts.end());
    return shifts;
  };
  const auto subtract = shifts_of(HumMethod::subtract);
  const auto notch = shifts_of(HumMethod::notch);
  ASSERT_GT(subtract.size(), 80u);
  const std::size_t median = subtract.size() / 2, p90 = subtract.size() * 9 / 10;
  std::printf(
      "onset shift by hum removal: subtract median %.2f ms, p90 %.2f ms; notch %.2f, %.2f\n",
      subtract[median] * 1e3, subtract[p90] * 1e3, notch[median] * 1e3, notch[p90] * 1e3);
  EXPECT_LE(subtract[median], 0.5e-3);
  EXPECT_LE(subtract[p90], 5e-3);
  EXPECT_LE(subtract[median], notch[median]);
  EXPECT_LE(subtract[p90], notch[p90]);
}

}  // namespace
}  // namespace scincus::emg
