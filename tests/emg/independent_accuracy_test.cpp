// Onset accuracy on records from a generator built differently from emg/synth
// (tests/emg/independent_emg.hpp: resonator-shaped bursts with lognormal amplitudes and smooth
// edges, varying duty, 50/60 Hz hum with harmonics, DC and drifting baseline, ECG-like beats),
// scored by the test's own matcher, and compared with a plain reference detector written here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "emg/bursts.hpp"
#include "tests/emg/independent_emg.hpp"

namespace scincus::emg {
namespace {

using testing::IndependentEmgOptions;
using testing::make_independent_emg;
using testing::score_independent;

// The plain reference: high-pass by subtracting a 20 ms moving mean, moving RMS over 25 ms, a
// threshold of rest mean + 3 SD over the record's known quiet first second, runs of at least 30 ms,
// gaps under 50 ms merged; onset = the run's first sample. No band-pass, no hum handling, no
// refinement: what a lab would write in an afternoon.
core::BurstTable reference_detector(const core::EmgRecording& recording, double rest_s) {
  core::BurstTable found;
  const double fs = recording.fs_hz;
  const std::ptrdiff_t n = recording.sample_count();
  const auto samples = [&](double s) { return std::max<std::ptrdiff_t>(1, std::lround(s * fs)); };
  const std::ptrdiff_t mean_w = samples(0.020), rms_w = samples(0.025);
  for (int c = 0; c < recording.channel_count(); ++c) {
    const std::size_t count = std::size_t(n);
    std::vector<double> x(count), prefix(count + 1, 0.0);
    for (std::ptrdiff_t i = 0; i < n; ++i)
      prefix[std::size_t(i + 1)] = prefix[std::size_t(i)] + recording.samples(c, i);
    auto window_mean = [&](const std::vector<double>& p, std::ptrdiff_t i, std::ptrdiff_t w) {
      const std::ptrdiff_t lo = std::max<std::ptrdiff_t>(0, i - w / 2);
      const std::ptrdiff_t hi = std::min<std::ptrdiff_t>(n, lo + w);
      return (p[std::size_t(hi)] - p[std::size_t(lo)]) / double(hi - lo);
    };
    for (std::ptrdiff_t i = 0; i < n; ++i)
      x[std::size_t(i)] = recording.samples(c, i) - window_mean(prefix, i, mean_w);
    std::vector<double> sq(count + 1, 0.0), rms(count);
    for (std::ptrdiff_t i = 0; i < n; ++i)
      sq[std::size_t(i + 1)] = sq[std::size_t(i)] + x[std::size_t(i)] * x[std::size_t(i)];
    for (std::ptrdiff_t i = 0; i < n; ++i)
      rms[std::size_t(i)] = std::sqrt(window_mean(sq, i, rms_w));
    const std::ptrdiff_t rest = samples(rest_s);
    double mean = 0, ss = 0;
    for (std::ptrdiff_t i = 0; i < rest; ++i) mean += rms[std::size_t(i)];
    mean /= double(rest);
    for (std::ptrdiff_t i = 0; i < rest; ++i) ss += std::pow(rms[std::size_t(i)] - mean, 2);
    const double threshold = mean + 3.0 * std::sqrt(ss / double(rest - 1));
    std::vector<std::pair<std::ptrdiff_t, std::ptrdiff_t>> runs;
    for (std::ptrdiff_t i = 0; i < n;) {
      if (rms[std::size_t(i)] <= threshold) {
        ++i;
        continue;
      }
      const std::ptrdiff_t start = i;
      while (i < n && rms[std::size_t(i)] > threshold) ++i;
      if (i - start < samples(0.030)) continue;
      if (!runs.empty() && start - runs.back().second < samples(0.050))
        runs.back().second = i;
      else
        runs.push_back({start, i});
    }
    for (const auto& [on, off] : runs) {
      core::Burst b;
      b.channel = c;
      b.onset_s = double(on) / fs;
      b.offset_s = double(off) / fs;
      found.push_back(b);
    }
  }
  return found;
}

// Bursts on one channel must be at least min_gap apart after refinement (the burst-logic
// invariant the detector promises).
void expect_gaps_hold(const EmgAnalysis& analysis, double min_gap_s) {
  for (const auto& channel : analysis.channels) {
    for (std::size_t i = 1; i < channel.bursts.size(); ++i) {
      EXPECT_GE(channel.bursts[i].onset_s - channel.bursts[i - 1].offset_s, min_gap_s - 1e-9)
          << channel.name << " at " << channel.bursts[i].onset_s;
    }
  }
}

// Criteria (the accuracy targets): ≤ 2 ms median onset error at 10 dB and ≤ 8 ms at 3 dB, ≤ 2 %
// missed, ≤ 1 false burst per 100 true ones, and at least as good as the reference on the same
// arrays. The truth onset is the first sample of each 2–5 ms raised-cosine rise; refinement fits a
// rise on the causal band-pass (emg/edge_refinement.hpp), 1.6–1.7 ms at 10 dB. Before, the step
// model on the zero-phase signal reached 2.3–2.4 ms, a late bias in the rise (+2.3 ms once the
// filter's precursor no longer pulled onsets early). Defaults throughout (mains auto): the hum is
// found and removed per channel. 4 kHz, 30 s, 8 channels at 50 Hz and 4 at 60 Hz.
TEST(IndependentEmg, OnsetAccuracyAt10And3Db) {
  struct Case {
    double snr_db, hum_hz, fs_hz, max_median_ms;
    int channels;
  };
  for (const Case& k : {Case{10, 50, 4000, 2, 8}, Case{3, 50, 4000, 8, 8}, Case{10, 60, 4000, 2, 4},
                        Case{3, 60, 4000, 8, 4}}) {
    IndependentEmgOptions o;
    o.seed = unsigned(100 + k.snr_db + k.hum_hz);
    o.snr_db = k.snr_db;
    o.hum_hz = k.hum_hz;
    o.fs_hz = k.fs_hz;
    o.channels = k.channels;
    const auto record = make_independent_emg(o);
    BurstOptions options;
    const auto analysis = analyze_emg(record.recording, options);
    const auto score = score_independent(record.truth, analysis.bursts());
    const auto reference =
        score_independent(record.truth, reference_detector(record.recording, 1.0));
    std::string label = std::to_string(int(k.snr_db));
    label.append(" dB, ").append(std::to_string(int(k.hum_hz))).append(" Hz hum");
    ASSERT_GT(score.truth, 200) << label;
    EXPECT_LE(score.median_onset_error_s(), k.max_median_ms * 1e-3) << label;
    EXPECT_LE(double(score.missed), 0.02 * score.truth) << label;
    EXPECT_LE(double(score.false_bursts), 0.01 * score.truth) << label;
    EXPECT_LE(score.median_onset_error_s(), reference.median_onset_error_s()) << label;
    EXPECT_LE(score.missed + score.false_bursts, reference.missed + reference.false_bursts)
        << label;
    expect_gaps_hold(analysis, options.min_gap_ms * 1e-3);
    std::printf(
        "[ %s ] %d bursts: median onset %.2f ms, missed %d, false %d | reference %.2f ms, "
        "missed %d, false %d\n",
        label.c_str(), score.truth, score.median_onset_error_s() * 1e3, score.missed,
        score.false_bursts, reference.median_onset_error_s() * 1e3, reference.missed,
        reference.false_bursts);
  }
}

// Wider amplitude spreads than the default log-SD 0.2, at 3 dB, seeds 1–5 (about 2040 bursts per
// row): log-SD 0.5 without ECG and 0.4 with it. The weakest bursts of these resonator carriers
// (centres 70–160 Hz) have most of their power below 100 Hz and failed the ECG rule: 65 and 46
// missed (3.2 % and 2.3 %) before the low-frequency test (emg/low_frequency_burst.hpp), 24 and 19
// with it. Asserted: ≤ 2 % missed and ≤ 1 false per 100.
TEST(IndependentEmg, WideAmplitudeSpreadAt3Db) {
  struct Case {
    double log_sd, ecg;
  };
  for (const Case& k : {Case{0.5, 0.0}, Case{0.4, 8.0}}) {
    int truth = 0, missed = 0, false_bursts = 0;
    for (unsigned seed = 1; seed <= 5; ++seed) {
      IndependentEmgOptions o;
      o.seed = seed;
      o.snr_db = 3.0;
      o.amplitude_log_sd = k.log_sd;
      o.ecg_amplitude = k.ecg;
      const auto record = make_independent_emg(o);
      const auto score =
          score_independent(record.truth, analyze_emg(record.recording, BurstOptions{}).bursts());
      truth += score.truth;
      missed += score.missed;
      false_bursts += score.false_bursts;
    }
    std::printf("[ 3 dB, log-SD %.1f, ECG %.0f ] %d bursts: missed %d (%.2f %%), false %d\n",
                k.log_sd, k.ecg, truth, missed, 100.0 * missed / truth, false_bursts);
    ASSERT_GT(truth, 1500);
    EXPECT_LE(double(missed), 0.02 * truth) << k.log_sd;
    EXPECT_LE(double(false_bursts), 0.01 * truth) << k.log_sd;
  }
}

// Constructed (issue's failure): a 5 ms blip 20 ms before a 100 ms run. Dropping short runs
// before merging keeps the onset at the run's start; merging first would put it 25 ms early.
TEST(IndependentEmg, BlipBeforeBurstIsNotGluedOn) {
  std::vector<double> x(1000, 0.0);
  for (int i = 100; i < 105; ++i) x[std::size_t(i)] = 1.0;  // blip, 5 samples
  for (int i = 125; i < 225; ++i) x[std::size_t(i)] = 1.0;  // burst, gap 20 < min_gap 50
  const auto runs = threshold_intervals(x, 0.5, 30, 50);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].onset, 125u);
  EXPECT_EQ(runs[0].offset, 225u);
}

}  // namespace
}  // namespace scincus::emg
