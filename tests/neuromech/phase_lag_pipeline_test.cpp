// Phase lags end to end through the neuromech API on coherent trials whose midline is not
// core::BodyWave: noisy marker tracks of the fixed-head sine and of the tail-growing wave
// (tests/neuromech/midline_families.hpp) → midline_curvature → measure_phase_lags →
// estimate_wave_speeds, with EMG onsets placed at known lags after the exact maximal convexity
// (golden-section search on the family's closed-form curvature) plus Gaussian onset jitter.
//
// Onset jitter: 2 ms SD stands for a 12-dB recording and 8 ms for a 3-dB one (the onset errors the
// EMG detector is held to at 10 and 3 dB, docs/emg.md); markers carry 0.3 px of noise at 4 px/mm.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "core/phase.hpp"
#include "neuromech/cycles.hpp"
#include "neuromech/phase_lags.hpp"
#include "neuromech/wave_speeds.hpp"
#include "tests/neuromech/midline_families.hpp"
#include "tracking/midline_curvature.hpp"

namespace scincus::neuromech {
namespace {

using testing::Family;
using testing::Midline;

constexpr double kSvl = 0.09;
constexpr double kFps = 250.0;
// s: 1600 frames, 16 cycles at 2.5 Hz. With 8 cycles the onset jitter alone moves the fitted
// v_EMG by ≈ 1.1 % (SD; 2 ms over 36 onsets spread over 0.3–1.1 SVL), too close to the 3 % bound.
constexpr double kDuration = 6.4;
constexpr double kNoiseM = 0.3 / 4.0 * 1e-3;

double true_lag(double s_svl) {
  return 0.15 - 0.3 * (s_svl - 0.3);
}  // cycles

struct Trial {
  Midline midline;
  std::vector<Electrode> electrodes;
  // Exact crest times per electrode (ascending) and the bursts placed after them.
  std::vector<std::vector<double>> crests;
  core::BurstTable bursts;
};

Trial make_trial(Family f, const std::vector<core::Side>& sides, double jitter_s, unsigned seed) {
  Trial trial;
  trial.midline.family = f;
  trial.midline.a_over_lambda = f == Family::growing ? 0.15 : 0.3;
  trial.midline.tail_a_over_lambda = 0.3;
  trial.midline.prepare();
  const double T = trial.midline.period();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> jitter(0.0, jitter_s);
  int c = 0;
  for (double svl : {0.3, 0.5, 0.7, 0.9, 1.1}) {
    std::string name(1, 'e');  // appended: GCC 12 warns falsely (-Wrestrict) on "e" + std::string
    name.append(std::to_string(c));
    const Electrode e{c, name, svl, svl * kSvl, sides[std::size_t(c)]};
    trial.electrodes.push_back(e);
    trial.crests.push_back(testing::exact_crests(trial.midline, e.s_m, e.side, 0.0, kDuration));
    for (double t : trial.crests.back()) {
      core::Burst b;
      b.channel = c;
      b.onset_s = t + true_lag(svl) * T + jitter(rng);
      b.offset_s = b.onset_s + 0.3 * T;
      b.duration_s = b.offset_s - b.onset_s;
      if (b.onset_s > 0.0 && b.offset_s < kDuration) trial.bursts.push_back(b);
    }
    ++c;
  }
  return trial;
}

struct Measured {
  std::vector<ElectrodeLags> lags;
  WaveSpeeds speeds;
};

Measured measure(const Trial& trial) {
  const auto& m = trial.midline;
  const auto marker_s = testing::marker_positions(m, 10);
  const auto tracks = m.tracks(marker_s, kFps, kDuration, kNoiseM, 11);
  tracking::CurvatureOptions options;
  options.marker_positions_s_m = marker_s;
  for (const auto& e : trial.electrodes) options.positions_s_m.push_back(e.s_m);
  std::sort(options.positions_s_m.begin(), options.positions_s_m.end());
  const auto field = tracking::midline_curvature(tracks, options);
  // The period is the true one: the wave fit recovers f to 0.1 % (docs/tracking.md), which this
  // test does not exercise.
  const double T = m.period();
  const auto cycles =
      cut_cycles(field.times_s.front(), field.times_s.back(), T, field.times_s.front());
  Measured out;
  out.lags = measure_phase_lags(field, T, trial.electrodes, trial.bursts, cycles);
  out.speeds = estimate_wave_speeds(out.lags, T);
  return out;
}

double true_speed_ratio(const Trial& trial) {
  std::vector<testing::ElectrodeEvents> events;
  for (std::size_t e = 0; e < trial.electrodes.size(); ++e) {
    const auto& electrode = trial.electrodes[e];
    const double shift =
        electrode.side != trial.electrodes[0].side ? 0.5 * trial.midline.period() : 0.0;
    events.push_back({electrode.s_m, trial.crests[e], true_lag(electrode.s_svl), shift});
  }
  return testing::true_speed_ratio(events, trial.midline.period());
}

// ratio_tolerance: relative bound on v_EMG / v_curvature; 0: three of the reported standard errors
// (at 3-dB-like jitter the onsets alone scatter the ratio by ≈ 3 % (1 SD) over 16 cycles, so a
// fixed 3 % bound would test the random draw, not the method; the reported SE must then be
// honest).
void check_trial(const Trial& trial, double lag_tolerance, double ratio_tolerance,
                 const char* label) {
  const auto measured = measure(trial);
  ASSERT_EQ(measured.lags.size(), trial.electrodes.size());
  for (const auto& e : measured.lags) {
    const double truth = true_lag(e.electrode.s_svl);
    const auto& lag = e.onset_lag;
    std::printf(
        "%s %s s %.2f SVL: lag %+.4f (truth %+.4f, error %+.4f) SD %.4f n %d "
        "CI [%+.4f, %+.4f]\n",
        label, e.electrode.side == core::Side::left ? "L" : "R", e.electrode.s_svl, lag.mean, truth,
        core::wrap_phase(lag.mean - truth), lag.sd, lag.n, lag.ci95_low, lag.ci95_high);
    EXPECT_NEAR(core::wrap_phase(lag.mean - truth), 0.0, lag_tolerance)
        << label << " electrode " << e.electrode.name;
    EXPECT_GE(lag.n, 14);
    ASSERT_TRUE(std::isfinite(lag.sd));
    // The bootstrap interval brackets the mean and has about the normal width 2·1.96·SD/√n.
    ASSERT_TRUE(std::isfinite(lag.ci95_low) && std::isfinite(lag.ci95_high));
    EXPECT_LE(lag.ci95_low, lag.mean);
    EXPECT_GE(lag.ci95_high, lag.mean);
    const double normal_width = 2.0 * 1.96 * lag.sd / std::sqrt(double(lag.n));
    EXPECT_GT(lag.ci95_high - lag.ci95_low, 0.5 * normal_width);
    EXPECT_LT(lag.ci95_high - lag.ci95_low, 1.5 * normal_width);
    // Cycle numbers: one per crest, consecutive (every crest has a burst here).
    for (std::size_t k = 0; k < e.cycles.size(); ++k) {
      ASSERT_TRUE(e.cycles[k].cycle.has_value());
      if (k > 0) {
        EXPECT_EQ(*e.cycles[k].cycle, *e.cycles[k - 1].cycle + 1) << label;
      }
    }
  }
  // The same crest carries the same number at every electrode: the crest at electrode e that
  // follows (by less than a cycle, plus half a cycle on the other side) crest k of electrode 0.
  const auto& first = measured.lags[0];
  const double T = trial.midline.period();
  for (const auto& e : measured.lags) {
    const double shift = e.electrode.side != first.electrode.side ? 0.5 * T : 0.0;
    for (const auto& c : e.cycles) {
      for (const auto& c0 : first.cycles) {
        const double delay = c.t_max_convex_s - shift - c0.t_max_convex_s;
        if (delay > -0.05 * T && delay < 0.95 * T) {
          EXPECT_EQ(*c.cycle, *c0.cycle) << label << " electrode " << e.electrode.name;
        }
      }
    }
  }
  const double ratio = measured.speeds.ratio.value, truth = true_speed_ratio(trial);
  const double se = measured.speeds.ratio.se;
  std::printf("%s v_EMG/v_curvature %.4f ± %.4f (truth %.4f, %+.2f %%)\n", label, ratio, se, truth,
              100.0 * (ratio / truth - 1.0));
  if (ratio_tolerance > 0.0) {
    EXPECT_NEAR(ratio / truth, 1.0, ratio_tolerance) << label;
  } else {
    EXPECT_NEAR(ratio, truth, 3.0 * se) << label;
  }
}

const std::vector<core::Side> kRight(5, core::Side::right);
const std::vector<core::Side> kMixed = {core::Side::right, core::Side::left, core::Side::right,
                                        core::Side::left, core::Side::right};

TEST(PhaseLagPipeline, FixedHeadSineAt12dBJitter) {
  check_trial(make_trial(Family::fixed_head, kRight, 0.002, 21), 0.01, 0.03, "fixed_head 2ms");
}

TEST(PhaseLagPipeline, GrowingWaveAt12dBJitterBothSides) {
  check_trial(make_trial(Family::growing, kMixed, 0.002, 22), 0.01, 0.03, "growing 2ms");
}

TEST(PhaseLagPipeline, FixedHeadSineAt3dBJitter) {
  check_trial(make_trial(Family::fixed_head, kRight, 0.008, 23), 0.03, 0.0, "fixed_head 8ms");
}

TEST(PhaseLagPipeline, GrowingWaveAt3dBJitterBothSides) {
  check_trial(make_trial(Family::growing, kMixed, 0.008, 24), 0.03, 0.0, "growing 8ms");
}

TEST(PhaseLagPipeline, BootstrapIsDeterministic) {
  // Same phases, same seed: the same interval; another seed: a different one (constructed).
  const std::vector<double> phases = {0.1, 0.12, 0.07, 0.15, 0.09, 0.11, 0.13};
  const auto a = circular_stats(phases, 500, 5), b = circular_stats(phases, 500, 5);
  const auto c = circular_stats(phases, 500, 6);
  EXPECT_EQ(a.ci95_low, b.ci95_low);
  EXPECT_EQ(a.ci95_high, b.ci95_high);
  EXPECT_NE(a.ci95_low, c.ci95_low);
  EXPECT_TRUE(std::isnan(circular_stats({0.2}, 500, 5).ci95_low));
  // Across the wrap the interval stays contiguous around the mean (≈ 0.5).
  const auto wrap = circular_stats({0.49, -0.49, 0.48, -0.48, 0.5}, 500, 5);
  EXPECT_LT(wrap.ci95_high - wrap.ci95_low, 0.05);
}

}  // namespace
}  // namespace scincus::neuromech
