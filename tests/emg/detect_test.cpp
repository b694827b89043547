// Burst detection on constructed ground truth (the synthetic generator's known bursts) and the
// hard cases of the detector.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "emg/bursts.hpp"
#include "emg/envelope.hpp"
#include "emg/evaluate.hpp"
#include "emg/readers.hpp"
#include "emg/synth.hpp"

namespace scincus::emg {
namespace {

SynthOptions short_record(double snr_db) {
  SynthOptions o;
  o.fs_hz = 4000;
  o.duration_s = 6.0;
  o.channels = 2;
  o.snr_db = snr_db;
  o.seed = 7;
  return o;
}

TEST(ThresholdIntervals, MinDurationDropsThenMinGapMerges) {
  // Constructed: runs [2,4) (2 < 3 samples: dropped first), [5,9), [10,13) (gap 1 < 2: merged to
  // [5,13)), [20,21) (too short). Merging first would have glued [2,4) on: onset 2, not 5.
  std::vector<double> x(30, 0.0);
  for (int i : {2, 3, 5, 6, 7, 8, 10, 11, 12, 20}) x[std::size_t(i)] = 1.0;
  const auto runs = threshold_intervals(x, 0.5, 3, 2);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].onset, 5u);
  EXPECT_EQ(runs[0].offset, 13u);
}

TEST(Envelope, TkeoOfSinusoidIsConstant) {
  // Analytic: for x = A sin(ωn + φ), x[n]² − x[n−1]x[n+1] = A² sin²ω.
  std::vector<double> x(100);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 2.0 * std::sin(0.3 * double(i) + 0.1);
  const auto psi = tkeo(x);
  for (std::size_t i = 1; i + 1 < x.size(); ++i)
    EXPECT_NEAR(psi[i], 4.0 * std::sin(0.3) * std::sin(0.3), 1e-12);
  const auto rms = moving_rms(std::vector<double>(50, -3.0), 7);
  for (double v : rms) EXPECT_NEAR(v, 3.0, 1e-12);
}

// Constructed ground truth at three SNRs, every method. Tolerances: the bench (docs/emg.md)
// measures medians of ≈0.5–1.5 ms at ≥ 10 dB and ≈2–4 ms at 3 dB on 4 kHz records; the bounds
// below are the accuracy targets (2 ms at 10 dB, 10 ms at 3 dB) with a 1.5× margin for the small
// sample of bursts in a test-sized record.
TEST(Detect, SyntheticOnsetsAtSeveralSnrs) {
  for (const Method method : {Method::threshold, Method::double_threshold, Method::tkeo}) {
    for (const double snr : {20.0, 10.0, 3.0}) {
      const auto o = short_record(snr);
      const auto bursts = rhythmic_bursts(o);
      const auto truth = truth_table(o, bursts);
      BurstOptions options;
      options.method = method;
      const auto analysis = analyze_emg(render_emg(o, bursts), options);
      const auto score = score_detection(truth, analysis.bursts(), o.channels, o.duration_s);
      const double onset_bound = snr >= 10 ? 3e-3 : 15e-3;
      EXPECT_EQ(score.missed, 0) << to_string(method) << " " << snr;
      EXPECT_EQ(score.false_bursts, 0) << to_string(method) << " " << snr;
      EXPECT_LT(score.median_onset_error_s(), onset_bound) << to_string(method) << " " << snr;
      EXPECT_LT(score.median_offset_error_s(), snr >= 10 ? 7.5e-3 : 20e-3)
          << to_string(method) << " " << snr;
    }
  }
}

// Constructed: the same bursts with a large DC offset and slow drift (30× the noise) are found at
// the same times, since drift is removed and then high-passed.
TEST(Detect, DcOffsetAndDriftDoNotMoveBursts) {
  auto o = short_record(10);
  const auto bursts = rhythmic_bursts(o);
  const auto clean = analyze_emg(render_emg(o, bursts), {}).bursts();
  o.drift_sd = 300.0;
  const auto drifting = analyze_emg(render_emg(o, bursts), {}).bursts();
  ASSERT_EQ(clean.size(), drifting.size());
  for (std::size_t i = 0; i < clean.size(); ++i) {
    EXPECT_NEAR(clean[i].onset_s, drifting[i].onset_s, 2e-3);
  }
}

// Constructed: saturating the amplifier (clipping at 1.5× the burst SD) flattens bursts but keeps
// them bursts, with the same onsets to within the envelope's resolution.
TEST(Detect, ClippedBurstsAreStillFound) {
  const auto o = short_record(20);
  const auto bursts = rhythmic_bursts(o);
  auto rec = render_emg(o, bursts);
  const double limit = 1.5 * o.noise_sd * std::pow(10.0, o.snr_db / 20);
  for (std::ptrdiff_t i = 0; i < rec.samples.size(); ++i) {
    rec.samples.data()[i] = std::clamp(rec.samples.data()[i], -limit, limit);
  }
  const auto score = score_detection(truth_table(o, bursts), analyze_emg(rec, {}).bursts(),
                                     o.channels, o.duration_s);
  EXPECT_EQ(score.missed, 0);
  EXPECT_EQ(score.false_bursts, 0);
  EXPECT_LT(score.median_onset_error_s(), 3e-3);
}

// Constructed: a burst active from t = 0 and one still active at the end are reported, with their
// open ends marked (onset = record start, offset = record end), not dropped.
TEST(Detect, BurstAtStartAndOffTheEndAreOpen) {
  SynthOptions o = short_record(15);
  o.channels = 1;
  const std::vector<SynthBurst> bursts = {
      {0, 0.0, 0.4, 1.0}, {0, 2.0, 2.3, 1.0}, {0, 5.7, 6.0, 1.0}};
  BurstOptions options;
  options.rest_auto = false;
  options.rest_start_s = 3.0;
  options.rest_end_s = 5.0;
  const auto found = analyze_emg(render_emg(o, bursts), options).bursts();
  ASSERT_EQ(found.size(), 3u);
  EXPECT_TRUE(found[0].open_onset);
  EXPECT_NEAR(found[0].onset_s, 0.0, 1e-12);
  EXPECT_NEAR(found[0].offset_s, 0.4, 5e-3);
  EXPECT_FALSE(found[1].open);
  EXPECT_TRUE(found[2].open);
  EXPECT_NEAR(found[2].offset_s, o.duration_s, 1e-9);
  EXPECT_NEAR(found[2].onset_s, 5.7, 3e-3);
  // Intensity = area / duration; the bursts have the same amplitude, so similar intensities, and
  // the normalized intensity is far above rest (constructed: 15 dB over white noise).
  EXPECT_GT(found[1].normalized_intensity, 5.0);
  EXPECT_NEAR(found[1].intensity, found[1].area / found[1].duration_s, 1e-15);
}

// Constructed: ECG-like spikes (Ricker wavelets σ = 8 ms, ~1.2 per second, 20× and 60× the noise)
// on a record with real bursts, default settings. The spikes' energy lies below ~60 Hz (Ricker
// peak 1/(πσ√2) ≈ 28 Hz; at 100 Hz the spectrum is down by e^{-12.6}), so they pass the 20 Hz
// band edge and cross the envelope threshold, but carry no power above spike_reject_hz = 100 Hz
// (8th-order high-pass), where every EMG burst does: the default spike rule drops them and keeps
// every true burst. With
// the rule off (spike_reject_hz = 0) they do become bursts, so the test shows what it guards.
TEST(Detect, EcgSpikesAreNotBursts) {
  for (const double amplitude : {20.0, 60.0}) {
    SynthOptions o = short_record(10);
    o.channels = 1;
    o.ecg_rate_hz = 1.2;
    o.ecg_amplitude = amplitude;
    const std::vector<SynthBurst> bursts = {{0, 2.0, 2.4, 1.0}, {0, 4.0, 4.5, 1.0}};
    BurstOptions options;
    options.rest_window_s = 0.3;
    const auto rec = render_emg(o, bursts);
    for (const Method method : {Method::threshold, Method::double_threshold, Method::tkeo}) {
      options.method = method;
      const auto analysis = analyze_emg(rec, options);
      const auto score =
          score_detection(truth_table(o, bursts), analysis.bursts(), 1, o.duration_s);
      EXPECT_EQ(score.false_bursts, 0) << to_string(method) << " " << amplitude;
      EXPECT_EQ(score.missed, 0) << to_string(method) << " " << amplitude;
      // At 60× a spike that lands on a burst's onset is merged into it and pulls it early by up
      // to ~20 ms (docs/emg.md, ECG contamination); the onset bound is asserted at 20×.
      if (amplitude < 30) {
        EXPECT_LT(score.median_onset_error_s(), 3e-3) << to_string(method) << " " << amplitude;
      }
      EXPECT_GT(analysis.channels[0].rejected_spikes, 0) << to_string(method) << " " << amplitude;
    }
    BurstOptions without_rule;
    without_rule.rest_window_s = 0.3;
    without_rule.spike_reject_hz = 0;
    const auto unguarded = analyze_emg(rec, without_rule).bursts();
    EXPECT_GT(score_detection(truth_table(o, bursts), unguarded, 1, o.duration_s).false_bursts, 0)
        << amplitude;
  }
}

// Constructed: a record of baseline noise and mains hum only (3× and 30× the noise SD, 50 Hz at
// 4 kHz and 60 Hz at 10 kHz), analysed with the mains found (auto) or forced, removed by
// subtraction or by the notch: no burst anywhere, the first and last 0.2 s included (where the
// notch used to ring on the reflected hum), for every method.
TEST(Detect, NotchedHumOnlyRecordHasNoBursts) {
  for (const double hum_hz : {50.0, 60.0}) {
    for (const double hum_sd : {3.0, 30.0}) {
      SynthOptions o = short_record(10);
      o.fs_hz = hum_hz == 50.0 ? 4000.0 : 10000.0;
      o.hum_hz = hum_hz;
      o.hum_sd = hum_sd;
      const auto rec = render_emg(o, {});
      for (const Mains mains : {Mains::detect, hum_hz == 50.0 ? Mains::hz50 : Mains::hz60}) {
        for (const HumMethod removal : {HumMethod::subtract, HumMethod::notch}) {
          BurstOptions options;
          options.notch = mains;
          options.hum_method = removal;
          for (const Method method : {Method::threshold, Method::double_threshold, Method::tkeo}) {
            options.method = method;
            const auto analysis = analyze_emg(rec, options);
            EXPECT_TRUE(analysis.channels[0].hum.removed);
            const auto found = analysis.bursts();
            EXPECT_TRUE(found.empty())
                << to_string(method) << " " << to_string(removal) << " " << hum_hz << " Hz, "
                << hum_sd << "x: first at " << (found.empty() ? 0.0 : found[0].onset_s);
          }
        }
      }
    }
  }
}

TEST(Detect, TooShortRestIsAnError) {
  const auto o = short_record(10);
  const auto rec = render_emg(o, rhythmic_bursts(o));
  BurstOptions options;
  options.rest_auto = false;
  options.rest_start_s = 0.1;
  options.rest_end_s = 0.15;  // 50 ms < min_rest_s = 100 ms
  try {
    analyze_emg(rec, options);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "--rest");
    EXPECT_NE(std::string(e.what()).find("at least 0.1 s"), std::string::npos) << e.what();
  }
  options.rest_start_s = 7.0;
  options.rest_end_s = 8.0;  // wholly past the end of the 6 s record
  EXPECT_THROW(analyze_emg(rec, options), core::InputError);
  options.rest_start_s = 5.96;
  options.rest_end_s = 7.0;  // reaches past the end, 40 ms left inside: too short once clipped
  EXPECT_THROW(analyze_emg(rec, options), core::InputError);
  BurstOptions automatic;
  automatic.rest_window_s = 10.0;  // longer than the record: no automatic rest
  EXPECT_THROW(analyze_emg(rec, automatic), core::InputError);
}

// A rest window reaching outside the record (--rest 0:0.2 on a record whose first
// sample is at 0.001 s) is clipped to the record with a warning, not refused.
TEST(Detect, RestWindowOutsideTheRecordIsClippedWithANote) {
  auto o = short_record(10);
  auto rec = render_emg(o, rhythmic_bursts(o));
  rec.time_offset_s = 0.001;
  BurstOptions options;
  options.rest_auto = false;
  options.rest_start_s = 0.0;
  options.rest_end_s = 0.2;
  const auto analysis = analyze_emg(rec, options);
  for (const auto& channel : analysis.channels) {
    EXPECT_DOUBLE_EQ(channel.rest_start_s, 0.001);
    EXPECT_NEAR(channel.rest_end_s, 0.2, 0.5 / o.fs_hz);
    ASSERT_EQ(channel.warnings.size(), 1u);
    EXPECT_NE(channel.warnings[0].find("clipped to 0.001:"), std::string::npos)
        << channel.warnings[0];
  }
  EXPECT_EQ(analysis.warnings().size(), 2u);
}

// Every option that divides by a length or a count is refused before any work, naming it
// (psd_segment = 0 used to crash in the Welch spectra).
TEST(Detect, DivisionStyleOptionsAreInputErrors) {
  const auto o = short_record(10);
  const auto rec = render_emg(o, rhythmic_bursts(o));
  auto expect_field = [&](BurstOptions options, const std::string& field) {
    try {
      analyze_emg(rec, options);
      ADD_FAILURE() << field << " accepted";
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.field(), field);
    }
  };
  BurstOptions bad;
  bad.psd_segment = 0;
  expect_field(bad, "psd_segment");
  bad = {};
  bad.psd_segment = -5;
  expect_field(bad, "psd_segment");
  bad = {};
  bad.min_rest_s = 0;
  expect_field(bad, "min_rest_s");
  bad = {};
  bad.hum_block_s = 0;
  expect_field(bad, "hum_block_s");
  bad = {};
  bad.long_window_ms = -80;
  expect_field(bad, "long_window_ms");
  bad = {};
  bad.hum_detect_ratio = 0.5;
  expect_field(bad, "hum_detect_ratio");
  bad = {};
  bad.notch_harmonics = -1;
  expect_field(bad, "notch_harmonics");
  bad = {};
  bad.rms_window_ms = 0;
  expect_field(bad, "rms_window_ms");
  bad = {};
  bad.bonato_window_ms = 0;
  expect_field(bad, "bonato_window_ms");
  bad = {};
  bad.refine_window_ms = -1;
  expect_field(bad, "refine_window_ms");
}

// Constructed: a channel of zeros and one of a constant (dead inputs) next to a live one: the
// dead ones are flagged with a warning, get no bursts, and the live one is unaffected.
TEST(Detect, FlatChannelsAreWarned) {
  const auto o = short_record(10);
  auto rec = render_emg(o, rhythmic_bursts(o));
  rec.samples.row(1).setConstant(0.0);
  core::EmgRecording three = rec;
  three.samples.conservativeResize(3, rec.samples.cols());
  three.samples.row(2).setConstant(2048.0);
  three.channels.push_back({"ch3", {}, {}});
  const auto analysis = analyze_emg(three, BurstOptions{});
  EXPECT_FALSE(analysis.channels[0].flat);
  EXPECT_FALSE(analysis.channels[0].bursts.empty());
  EXPECT_EQ(analysis.channels[0].termination, core::Termination::converged);
  EXPECT_NE(analysis.channels[0].message.find("bursts above"), std::string::npos);
  for (int c : {1, 2}) {
    const auto& channel = analysis.channels[std::size_t(c)];
    EXPECT_TRUE(channel.flat);
    EXPECT_TRUE(channel.bursts.empty());
    ASSERT_EQ(channel.warnings.size(), 1u);
    EXPECT_NE(channel.warnings[0].find("flat channel"), std::string::npos);
    EXPECT_EQ(channel.termination, core::Termination::poor_fit);
    EXPECT_EQ(channel.message, channel.warnings[0]);
  }
  EXPECT_EQ(analysis.warnings().size(), 2u);
}

TEST(Detect, SamplingRateTooLowForBandIsAnError) {
  auto o = short_record(10);
  o.fs_hz = 800;
  o.burst_high_hz = 300;
  const auto rec = render_emg(o, {});
  try {
    analyze_emg(rec, {});  // default band 20–450 Hz needs fs > 900 Hz
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "--band");
    EXPECT_NE(std::string(e.what()).find("Nyquist"), std::string::npos) << e.what();
  }
}

TEST(Detect, NanRejectedNamingFirstIndexUnlessFilled) {
  auto o = short_record(10);
  o.channels = 1;
  auto rec = render_emg(o, {{0, 2.0, 2.5, 1.0}});
  rec.samples(0, 1234) = std::nan("");
  rec.samples(0, 1235) = std::nan("");
  auto copy = rec;
  try {
    check_finite(copy, "rec.csv", false);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sample 1234"), std::string::npos) << e.what();
  }
  EXPECT_EQ(check_finite(rec, "rec.csv", true), 2);
  EXPECT_TRUE(std::isfinite(rec.samples(0, 1234)));
  // Linear interpolation between the neighbours (constructed).
  EXPECT_NEAR(rec.samples(0, 1234), (2 * rec.samples(0, 1233) + rec.samples(0, 1236)) / 3, 1e-18);
}

TEST(Synth, DeterministicFromSeed) {
  const auto o = short_record(10);
  const auto a = render_emg(o, rhythmic_bursts(o));
  const auto b = render_emg(o, rhythmic_bursts(o));
  EXPECT_EQ(a.samples, b.samples);
  auto other = o;
  other.seed = 8;
  EXPECT_NE(render_emg(other, rhythmic_bursts(other)).samples, a.samples);
}

// Constructed: the measured plateau SNR of a rendered burst matches the requested one (burst power
// over baseline power in white noise, full band) within the sampling error of ~0.3 s of noise.
TEST(Synth, SnrIsBurstOverNoisePower) {
  SynthOptions o = short_record(6);
  o.channels = 1;
  const auto rec = render_emg(o, {{0, 2.0, 4.0, 1.0}});
  double burst = 0, rest = 0;
  for (std::ptrdiff_t i = 0; i < 4000; ++i) rest += std::pow(rec.samples(0, i), 2);
  for (std::ptrdiff_t i = 10000; i < 14000; ++i) burst += std::pow(rec.samples(0, i), 2);
  const double measured_db = 10 * std::log10((burst - rest) / rest);
  EXPECT_NEAR(measured_db, 6.0, 0.5);
}

}  // namespace
}  // namespace scincus::emg
