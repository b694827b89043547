// Onset accuracy on a third construction (tests/emg/ramped_emg.hpp: moving-average-difference
// carriers, LINEAR rises of 0–10 ms and falls of 5–15 ms, gamma amplitudes, coloured baseline,
// 50 Hz), so that the refinement's rise fit is not judged only on the raised-cosine rises of
// tests/emg/independent_emg.hpp it was developed against.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "emg/bursts.hpp"
#include "tests/emg/independent_emg.hpp"
#include "tests/emg/ramped_emg.hpp"

namespace scincus::emg {
namespace {

using testing::make_ramped_emg;
using testing::RampedEmgOptions;

// Signed onset errors (found − true, s) of the truth bursts the detector found, matched by largest
// overlap on the channel (the scorer of tests/emg/independent_emg.hpp, with the sign kept), and
// each truth burst's rise.
struct Signed {
  std::vector<double> errors_s, rises_s;
};
Signed signed_errors(const testing::RampedEmg& record, const core::BurstTable& found) {
  Signed out;
  for (std::size_t j = 0; j < record.truth.size(); ++j) {
    const auto& t = record.truth[j];
    const core::Burst* best = nullptr;
    double best_overlap = 0.0;
    for (const auto& d : found) {
      const double o = std::min(d.offset_s, t.offset_s) - std::max(d.onset_s, t.onset_s);
      if (d.channel == t.channel && o > best_overlap) {
        best_overlap = o;
        best = &d;
      }
    }
    if (!best) continue;
    out.errors_s.push_back(best->onset_s - t.onset_s);
    out.rises_s.push_back(record.rise_s[j]);
  }
  return out;
}

// Whether any found burst overlaps truth burst t on its channel.
bool found_on_its_channel(const core::BurstTable& found, const core::Burst& t) {
  return std::any_of(found.begin(), found.end(), [&](const core::Burst& d) {
    return d.channel == t.channel &&
           std::min(d.offset_s, t.offset_s) > std::max(d.onset_s, t.onset_s);
  });
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Each truth burst's in-band power over its channel's rest window, on the pipeline's filtered
// signal (what the detector sees).
std::vector<double> inband_ratios(const testing::RampedEmg& record, const EmgAnalysis& analysis,
                                  const BurstOptions& options) {
  const auto& recording = record.recording;
  std::vector<double> ratios(record.truth.size());
  for (int c = 0; c < recording.channel_count(); ++c) {
    std::vector<double> x(recording.samples.row(c).data(),
                          recording.samples.row(c).data() + recording.sample_count());
    filter_channel(x, recording.fs_hz, options);
    auto power = [&](double from_s, double to_s) {
      const auto i0 = std::size_t(from_s * recording.fs_hz);
      const auto i1 = std::size_t(to_s * recording.fs_hz);
      double sum = 0.0;
      for (std::size_t i = i0; i < i1; ++i) sum += x[i] * x[i];
      return sum / double(i1 - i0);
    };
    const auto& channel = analysis.channels[std::size_t(c)];
    const double rest = power(channel.rest_start_s, channel.rest_end_s);
    for (std::size_t j = 0; j < record.truth.size(); ++j) {
      const auto& t = record.truth[j];
      if (t.channel == c) ratios[j] = power(t.onset_s, t.offset_s) / rest;
    }
  }
  return ratios;
}

// The criteria at 10 dB and 3 dB: median onset ≤ 2 ms / ≤ 8 ms, ≤ 2 % missed, ≤ 1 false per 100;
// defaults throughout. At 3 dB this construction is harder than the independent one at the same
// nominal SNR (its carriers put part of their power above the 450 Hz band edge, and gamma(8)
// amplitudes fall below half the mean 5 % of the time: a median burst has 6× the rest's in-band
// power, the weakest tenth under 3.3×). The envelope threshold alone (h = 4) missed 37 of 346
// (10.7 %); with hysteresis (emg/hysteresis_extent.hpp) 11 (3.2 %), all long and weak (74–261 ms,
// 1.6–2.8× rest); with the long-window statistic (emg/long_window_energy.hpp) 6 (1.7 %); with
// the low-frequency test (emg/low_frequency_burst.hpp) 5 (1.4 %). On six other seeds of this
// construction it misses 0.6–3.8 % (43 of 2402 over all seven, 1.8 %, against 148 without the
// long window; 54 of 2395, 2.3 %, on seven seeds kept out of every choice of setting,
// docs/emg.md): the 2 % holds on this seed and over the seven, not on every seed. Also asserted:
// only weak bursts are missed, each below the median burst's in-band power.
TEST(RampedEmg, OnsetAccuracyAt10And3Db) {
  for (double snr_db : {10.0, 3.0}) {
    RampedEmgOptions o;
    o.fs_hz = 4000.0;
    o.snr_db = snr_db;
    o.seed = unsigned(7 + snr_db);
    const auto record = make_ramped_emg(o);
    BurstOptions options;
    const auto analysis = analyze_emg(record.recording, options);
    const auto found = analysis.bursts();
    const auto score = testing::score_independent(record.truth, found);
    const std::string label = std::to_string(int(snr_db)) + " dB";
    ASSERT_GT(score.truth, 300) << label;
    EXPECT_LE(score.median_onset_error_s(), (snr_db >= 10 ? 2e-3 : 8e-3)) << label;
    EXPECT_LE(double(score.false_bursts), 0.01 * score.truth) << label;
    double strongest_missed = 0.0, median_burst = 0.0;
    EXPECT_LE(double(score.missed), 0.02 * score.truth) << label;
    if (snr_db < 10) {
      const auto ratios = inband_ratios(record, analysis, options);
      median_burst = median(ratios);
      for (std::size_t j = 0; j < record.truth.size(); ++j) {
        const auto& t = record.truth[j];
        if (!found_on_its_channel(found, t))
          strongest_missed = std::max(strongest_missed, ratios[j]);
      }
      EXPECT_LT(strongest_missed, median_burst) << label;
    }
    std::printf(
        "[ ramped %s ] %d bursts: median onset %.2f ms, missed %d (in-band power of the "
        "strongest missed %.1fx rest, median burst %.1fx), false %d\n",
        label.c_str(), score.truth, score.median_onset_error_s() * 1e3, score.missed,
        strongest_missed, median_burst, score.false_bursts);
  }
}
// Bursts that start as steps (no rise) at 30 dB: the onset is the first active sample, neither
// early (the zero-phase filter's precursor) nor late (the causal pass's delay), to a sample.
TEST(RampedEmg, StepOnsetsAreUnbiased) {
  RampedEmgOptions o;
  o.fs_hz = 4000.0;
  o.snr_db = 30.0;
  o.max_rise_s = 0.0;
  const auto record = make_ramped_emg(o);
  const auto found = signed_errors(record, analyze_emg(record.recording, BurstOptions{}).bursts());
  ASSERT_GT(found.errors_s.size(), 300u);
  EXPECT_LE(std::abs(median(found.errors_s)), 0.25e-3);
  std::printf("[ ramped steps, 30 dB ] %zu bursts: signed median onset error %.2f ms\n",
              found.errors_s.size(), median(found.errors_s) * 1e3);
}

// The rise fit at 10 dB: short rises (under 2 ms) end within half a millisecond of their truth;
// what is left grows with the rise (the first part of a long linear rise is below the noise).
TEST(RampedEmg, OnsetErrorBySplitRise) {
  RampedEmgOptions o;
  o.fs_hz = 4000.0;
  o.snr_db = 10.0;
  o.seed = 17;
  const auto record = make_ramped_emg(o);
  const auto found = signed_errors(record, analyze_emg(record.recording, BurstOptions{}).bursts());
  std::vector<double> short_rises, long_rises;
  for (std::size_t i = 0; i < found.errors_s.size(); ++i) {
    if (found.rises_s[i] < 0.002) short_rises.push_back(found.errors_s[i]);
    if (found.rises_s[i] >= 0.008) long_rises.push_back(found.errors_s[i]);
  }
  ASSERT_GT(short_rises.size(), 40u);
  ASSERT_GT(long_rises.size(), 40u);
  EXPECT_LE(std::abs(median(short_rises)), 0.5e-3);
  EXPECT_LE(median(long_rises), 3e-3);
}

// The reference: an energy detector that is TOLD where each burst is (an oracle, written here and
// sharing nothing with emg/long_window_energy.hpp). It finds a truth burst of L samples when the
// mean square of the filtered channel over the burst's own extent stands h SDs above the mean
// square of L-sample windows of the same channel's rest (their empirical mean and SD; the rest
// is every sample 20 ms clear of a truth burst, joined end to end, windows every L/4 samples). No
// detector that must also find where the bursts are can beat it at the same h; what scincus misses
// beyond it is what the search costs. Per channel: the oracle's misses, and scincus's misses among
// the bursts the oracle finds.
struct OracleCount {
  int truth = 0, oracle_missed = 0, missed = 0, missed_beyond_oracle = 0;
};
OracleCount count_against_oracle(const testing::RampedEmg& record, const core::BurstTable& found,
                                 double h) {
  OracleCount out;
  const auto& recording = record.recording;
  const double fs = recording.fs_hz;
  const std::size_t n = std::size_t(recording.sample_count());
  const std::size_t clear = std::size_t(0.020 * fs);
  for (int c = 0; c < recording.channel_count(); ++c) {
    std::vector<double> x(recording.samples.row(c).data(), recording.samples.row(c).data() + n);
    filter_channel(x, fs, BurstOptions{});
    std::vector<double> prefix(n + 1, 0.0);  // prefix sums of x²
    for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + x[i] * x[i];
    std::vector<char> busy(n, 0);  // within `clear` of a truth burst on this channel
    for (const auto& t : record.truth) {
      if (t.channel != c) continue;
      const std::size_t a = std::size_t(t.onset_s * fs), b = std::size_t(t.offset_s * fs);
      for (std::size_t i = a > clear ? a - clear : 0; i < std::min(n, b + clear); ++i) busy[i] = 1;
    }
    std::vector<double> quiet_prefix(1, 0.0);  // prefix sums of x² over the burst-free samples
    for (std::size_t i = 0; i < n; ++i)
      if (!busy[i]) quiet_prefix.push_back(quiet_prefix.back() + x[i] * x[i]);
    const std::size_t quiet = quiet_prefix.size() - 1;
    for (const auto& t : record.truth) {
      if (t.channel != c) continue;
      ++out.truth;
      const std::size_t a = std::size_t(t.onset_s * fs), b = std::size_t(t.offset_s * fs);
      const std::size_t length = b - a;
      double sum = 0.0, sum_sq = 0.0;
      int windows = 0;
      for (std::size_t i = 0; i + length <= quiet; i += std::max<std::size_t>(1, length / 4)) {
        const double m = (quiet_prefix[i + length] - quiet_prefix[i]) / double(length);
        sum += m;
        sum_sq += m * m;
        ++windows;
      }
      EXPECT_GT(windows, 200) << "too little rest for the oracle's null on channel " << c;
      if (windows < 2) continue;
      const double mean = sum / windows, sd = std::sqrt(sum_sq / windows - mean * mean);
      const bool oracle_finds = (prefix[b] - prefix[a]) / double(length) >= mean + h * sd;
      const bool any = found_on_its_channel(found, t);
      out.oracle_missed += !oracle_finds;
      out.missed += !any;
      out.missed_beyond_oracle += oracle_finds && !any;
    }
  }
  return out;
}

// At 3 dB this construction's weakest bursts are below what any detector at h = 4 can see: over
// the seven seeds of docs/emg.md and the seven held out, the oracle above misses 1.25 % and
// 1.88 % of them. scincus misses 1.79 % and 2.25 %; 0.58 % and 0.54 % are bursts the oracle
// finds (1.08 % and 0.88 % before the low-frequency test, emg/low_frequency_burst.hpp, when two
// thirds of them had under 2× the rest's power above spike_reject_hz). Asserted: what scincus
// misses beyond the oracle stays under 1 % of the bursts on each set (without the long window,
// emg/long_window_energy.hpp, it is 4.95 % and 4.13 %).
TEST(RampedEmg, MissesBeyondAnOracleEnergyDetectorAreFewAt3Db) {
  for (unsigned first : {10u, 710u}) {
    OracleCount total;
    for (unsigned k = 0; k < 7; ++k) {
      RampedEmgOptions o;
      o.fs_hz = 4000.0;
      o.snr_db = 3.0;
      o.seed = first + 100 * k;
      const auto record = make_ramped_emg(o);
      BurstOptions options;
      const auto count =
          count_against_oracle(record, analyze_emg(record.recording, options).bursts(), options.h);
      total.truth += count.truth;
      total.oracle_missed += count.oracle_missed;
      total.missed += count.missed;
      total.missed_beyond_oracle += count.missed_beyond_oracle;
    }
    std::printf(
        "[ ramped 3 dB, seeds %u + 100k ] %d bursts: oracle misses %d (%.2f %%), scincus %d "
        "(%.2f %%), %d of them found by the oracle (%.2f %%)\n",
        first, total.truth, total.oracle_missed, 100.0 * total.oracle_missed / total.truth,
        total.missed, 100.0 * total.missed / total.truth, total.missed_beyond_oracle,
        100.0 * total.missed_beyond_oracle / total.truth);
    EXPECT_LE(double(total.missed_beyond_oracle), 0.01 * total.truth) << "seeds from " << first;
  }
}

}  // namespace
}  // namespace scincus::emg
