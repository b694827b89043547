// Phase lags, cycles and events against constructed ground truth
// (tests/neuromech/ground_truth.hpp).
#include "neuromech/phase_lags.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/phase.hpp"
#include "core/units.hpp"
#include "tests/neuromech/ground_truth.hpp"

namespace scincus::neuromech {
namespace {

using testing::Trial;

TEST(Phase, WrapsToHalfOpenInterval) {
  // Analytic: the definition's range is (−0.5, 0.5], 0.5 stays and −0.5 maps to 0.5.
  EXPECT_DOUBLE_EQ(core::wrap_phase(0.5), 0.5);
  EXPECT_DOUBLE_EQ(core::wrap_phase(-0.5), 0.5);
  EXPECT_NEAR(core::wrap_phase(0.75), -0.25, 1e-15);
  EXPECT_NEAR(core::wrap_phase(-1.2), -0.2, 1e-15);
  EXPECT_NEAR(core::wrap_phase(3.1), 0.1, 1e-14);
  EXPECT_NEAR(core::phase_lag_cycles(1.05, 1.0, 0.5), 0.1, 1e-14);
  EXPECT_NEAR(core::phase_lag_cycles(1.0, 1.05, 0.5), -0.1, 1e-14);
  EXPECT_NEAR(core::phase_lag_cycles(1.4, 1.0, 0.5), -0.2, 1e-14);  // 0.8 cycle wraps to −0.2
}

TEST(CircularStats, ClusterAcrossTheWrapHasSmallSpread) {
  // Constructed: values ±0.49, ±0.48 sit 0.01–0.02 from 0.5 on the circle.
  const auto stats = circular_stats({0.49, -0.49, 0.48, -0.48});
  EXPECT_NEAR(std::abs(stats.mean), 0.5, 1e-12);
  // Deviations ±0.01, ±0.02: sample SD sqrt((2·1e-4 + 2·4e-4)/3).
  EXPECT_NEAR(stats.sd, std::sqrt(1e-3 / 3.0), 1e-12);
  EXPECT_EQ(stats.n, 4);
  const auto single = circular_stats({0.2});
  EXPECT_NEAR(single.mean, 0.2, 1e-15);
  EXPECT_TRUE(std::isnan(single.sd));
}

TEST(Cycles, OnePerPeriodFromTheRecordStart) {
  // Constructed: 1 s at T = 0.3 s from t = 0 → cycles [0, 0.3), … [0.9, 1.2).
  const auto cycles = cut_cycles(0.0, 1.0, 0.3, 0.0);
  ASSERT_EQ(cycles.size(), 4u);
  EXPECT_NEAR(cycles[3].start_s, 0.9, 1e-12);
  core::BurstTable bursts(3);
  bursts[0].onset_s = 0.31;
  bursts[1].onset_s = 0.95;
  bursts[2].onset_s = 1.5;
  assign_cycles(bursts, cycles);
  EXPECT_EQ(bursts[0].cycle, 1);
  EXPECT_EQ(bursts[1].cycle, 3);
  EXPECT_FALSE(bursts[2].cycle.has_value());
  core::WaveParameters wave;
  EXPECT_THROW(period_from_wave(wave), core::InputError);
}

TEST(Events, MaximalConvexityMatchesDenseSearch) {
  // Reference: golden-section search on the analytic BodyWave curvature. The default refinement
  // (a quartic through the crest above half its height, ≈ ±1/6 cycle) leaves the crest's
  // fifth-order asymmetry: ≤ 1.6e-4 s (5e-4 cycles) at 3 Hz; allow 2e-4 s at a column of the
  // field (s = 0.028). Between columns the cubic interpolation in s adds the error of sampling a
  // curvature crest only ≈ 1 cm wide (A/λ = 0.2) every 4 mm: ≈ 0.5 % of κ, which moves the peak
  // by ≈ 2e-4 s (0.0007 cycles); allow 3e-4 s there.
  const Trial trial;
  const auto field = trial.curvature();
  for (core::Side side : {core::Side::left, core::Side::right}) {
    for (double s : {0.028, 0.027, 0.063, 0.099}) {
      const auto times = max_convexity_times(field, s, side, trial.period());
      const double tolerance = s == 0.028 ? 2e-4 : 3e-4;
      ASSERT_GE(times.size(), 4u);
      for (double t : times) {
        EXPECT_NEAR(t, trial.exact_max_convex(s, side, t), tolerance) << "s " << s;
        // The convex side really is convex there: κ has the sign opposite to concave_sign.
        EXPECT_LT(core::concave_sign(side) * trial.wave.curvature(s, t), 0.0);
      }
      for (std::size_t k = 1; k < times.size(); ++k) {
        EXPECT_NEAR(times[k] - times[k - 1], trial.period(), 2.0 * tolerance);
      }
    }
  }
  // Left and right maxima are half a cycle apart (analytic: κ changes sign every half period).
  const auto left = max_convexity_times(field, 0.05, core::Side::left, trial.period());
  const auto right = max_convexity_times(field, 0.05, core::Side::right, trial.period());
  EXPECT_NEAR(std::abs(core::phase_lag_cycles(left[1], right[1], trial.period())), 0.5, 1e-3);
}

TEST(Events, OutsideTheFieldIsAnInputError) {
  const Trial trial;
  const auto field = trial.curvature(11);
  EXPECT_THROW(field_at_position(field, 0.2), core::InputError);
  EXPECT_NO_THROW(field_at_position(field, 0.16));
}

std::vector<Electrode> five_electrodes(const Trial& trial, core::Side side) {
  std::vector<Electrode> electrodes;
  int c = 0;
  for (double svl : {0.3, 0.5, 0.7, 0.9, 1.1}) {
    electrodes.push_back({c, std::to_string(c), svl, svl * trial.svl_m, side});
    ++c;
  }
  return electrodes;
}

double true_lag(double s_svl) {
  return 0.10 - 0.15 * (s_svl - 0.3);
}  // cycles

// Bursts placed at the known lag after each exact maximal convexity.
core::BurstTable place_bursts(const Trial& trial, const std::vector<Electrode>& electrodes) {
  core::BurstTable bursts;
  const auto field = trial.curvature();
  for (const auto& e : electrodes) {
    for (double t : max_convexity_times(field, e.s_m, e.side, trial.period())) {
      const double exact = trial.exact_max_convex(e.s_m, e.side, t);
      core::Burst b;
      b.channel = e.channel;
      b.onset_s = exact + true_lag(e.s_svl) * trial.period();
      b.offset_s = b.onset_s + 0.3 * trial.period();
      b.duration_s = b.offset_s - b.onset_s;
      if (b.onset_s > 0.0 && b.offset_s < trial.duration_s) bursts.push_back(b);
    }
  }
  return bursts;
}

TEST(MeasuredLags, RecoverPlacedLagsPerElectrode) {
  // Constructed ground truth: onsets placed at lag(s) = 0.10 − 0.15 (s_svl − 0.3) cycles after the
  // exact maximal convexity. The only error is the event timing (≤ 3e-4 s = 1e-3 cycles, see
  // Events.MaximalConvexityMatchesDenseSearch).
  const Trial trial;
  const auto field = trial.curvature();
  for (core::Side side : {core::Side::left, core::Side::right}) {
    const auto electrodes = five_electrodes(trial, side);
    const auto bursts = place_bursts(trial, electrodes);
    const auto cycles = cut_cycles(0.0, trial.duration_s, trial.period(), 0.0);
    const auto lags = measure_phase_lags(field, trial.period(), electrodes, bursts, cycles);
    ASSERT_EQ(lags.size(), 5u);
    for (const auto& e : lags) {
      EXPECT_GE(e.onset_lag.n, 4) << e.electrode.name;
      EXPECT_NEAR(e.onset_lag.mean, true_lag(e.electrode.s_svl), 1e-3) << e.electrode.name;
      EXPECT_LT(e.onset_lag.sd, 1e-3);
      EXPECT_NEAR(e.offset_lag.mean, core::wrap_phase(true_lag(e.electrode.s_svl) + 0.3), 1e-3);
      for (const auto& c : e.cycles) EXPECT_TRUE(c.cycle.has_value());
    }
    const auto table = comparison_table(lags);
    ASSERT_EQ(table.size(), 5u);
    EXPECT_EQ(table[2].n_cycles, lags[2].onset_lag.n);
    EXPECT_FALSE(residual_rft(table[0]).has_value());
  }
}

TEST(MeasuredLags, OneBurstPerCrestTheLargestKept) {
  // Constructed: the placed bursts of RecoverPlacedLagsPerElectrode (area 1), plus before each a
  // small one (area 0.1) 0.1 cycles earlier, matched to the same crest. The small ones are left
  // out and counted; the lags are the placed ones, exactly as without them.
  const Trial trial;
  const auto field = trial.curvature();
  const auto electrodes = five_electrodes(trial, core::Side::left);
  auto bursts = place_bursts(trial, electrodes);
  for (auto& b : bursts) b.area = 1.0;
  const std::size_t placed = bursts.size();
  for (std::size_t i = 0; i < placed; ++i) {
    core::Burst noise = bursts[i];
    noise.onset_s -= 0.1 * trial.period();
    noise.offset_s = noise.onset_s + 0.05 * trial.period();
    noise.area = 0.1;
    if (noise.onset_s > 0.0) bursts.push_back(noise);
  }
  const auto cycles = cut_cycles(0.0, trial.duration_s, trial.period(), 0.0);
  const auto lags = measure_phase_lags(field, trial.period(), electrodes, bursts, cycles);
  int left_out = 0;
  for (const auto& e : lags) {
    left_out += e.bursts_sharing_a_crest;
    EXPECT_NEAR(e.onset_lag.mean, true_lag(e.electrode.s_svl), 1e-3) << e.electrode.name;
    EXPECT_LT(e.onset_lag.sd, 1e-3) << e.electrode.name;
    for (std::size_t k = 1; k < e.cycles.size(); ++k)
      EXPECT_NE(e.cycles[k].t_max_convex_s, e.cycles[k - 1].t_max_convex_s);
  }
  EXPECT_EQ(std::size_t(left_out), bursts.size() - placed);
}

TEST(MeasuredLags, LagNearHalfCycleStaysTogether) {
  // Constructed: lag 0.49 cycles with ±0.02 jitter straddles the wrap; the circular mean stays at
  // ≈ 0.49 (not ≈ 0) and the SD stays ≈ 0.02.
  const Trial trial;
  const auto field = trial.curvature();
  std::vector<Electrode> electrodes = {{0, "e0", 0.5, 0.045, core::Side::left}};
  core::BurstTable bursts;
  int k = 0;
  for (double t : max_convexity_times(field, 0.045, core::Side::left, trial.period())) {
    core::Burst b;
    b.onset_s = t + (0.49 + (k++ % 2 ? 0.02 : -0.02)) * trial.period();
    b.offset_s = b.onset_s + 0.05;
    if (b.onset_s < trial.duration_s) bursts.push_back(b);
  }
  const auto lags = measure_phase_lags(field, trial.period(), electrodes, bursts, {});
  ASSERT_EQ(lags.size(), 1u);
  EXPECT_NEAR(std::abs(core::wrap_phase(lags[0].onset_lag.mean - 0.49)), 0.0, 5e-3);
  EXPECT_NEAR(lags[0].onset_lag.sd, 0.02, 5e-3);
}

TEST(MeasuredLags, ElectrodeOutsideTheFieldGetsANote) {
  const Trial trial;
  const auto field = trial.curvature();
  std::vector<Electrode> electrodes = {{0, "far", 2.0, 0.3, core::Side::left}};
  const auto lags = measure_phase_lags(field, trial.period(), electrodes, {}, {});
  ASSERT_EQ(lags.size(), 1u);
  EXPECT_EQ(lags[0].onset_lag.n, 0);
  EXPECT_FALSE(lags[0].note.empty());
}

// A constructed torque: τ(s,t) = τ0 sin(2π (f t − s/Λ_τ) + φ0). The upward zero crossings of
// concave_sign(σ)·τ are known in closed form.
core::Field travelling_torque(const Trial& trial, const std::vector<double>& times,
                              double wavelength_m, double phase0) {
  core::Field field;
  field.name = "torque";
  field.units = "N m";
  field.sign_convention = core::kTorqueSign;
  field.times_s = times;
  for (int j = 0; j <= 32; ++j) field.positions_s_m.push_back(trial.length_m * j / 32.0);
  field.values.resize(Eigen::Index(times.size()), 33);
  for (std::size_t i = 0; i < times.size(); ++i) {
    for (int j = 0; j <= 32; ++j) {
      field.values(Eigen::Index(i), j) =
          1e-3 * std::sin(core::kTwoPi * (trial.f_hz * times[i] -
                                          field.positions_s_m[std::size_t(j)] / wavelength_m) +
                          phase0);
    }
  }
  return field;
}

TEST(PredictedLags, TorqueOnsetsMatchClosedForm) {
  // Reference: for side left (concave_sign +1) the onset is where sin(...) crosses zero upward:
  // f t − s/Λ_τ + φ0/2π = integer. The lag is then measured against the exact convexity maximum.
  const Trial trial;
  const double wavelength = 0.5, phase0 = 0.7;
  const auto electrodes = five_electrodes(trial, core::Side::left);
  auto expected_lag = [&](double s) {
    const double t_guess = 0.5;
    const double t_max = trial.exact_max_convex(s, core::Side::left, t_guess);
    // onset nearest t_max
    const double base = (s / wavelength - phase0 / core::kTwoPi) / trial.f_hz;
    const double k = std::round((t_max - base) * trial.f_hz);
    return core::phase_lag_cycles(base + k / trial.f_hz, t_max, trial.period());
  };
  // Multi-cycle torque on the trial clock, paired with the measured curvature.
  std::vector<double> times;
  for (int i = 0; i < 500; ++i) times.push_back(i / 250.0);
  const auto torque = travelling_torque(trial, times, wavelength, phase0);
  const auto curvature = trial.curvature();
  const auto lags = predict_phase_lags(torque, curvature, trial.period(), electrodes);
  // One period only (periodic), paired with the model curvature on the same clock.
  std::vector<double> one_period;
  for (int i = 0; i < 64; ++i) one_period.push_back(i * trial.period() / 64.0);
  const auto torque1 = travelling_torque(trial, one_period, wavelength, phase0);
  const auto curvature1 = model_curvature_field(trial.wave, one_period, curvature.positions_s_m);
  const auto lags1 = predict_phase_lags(torque1, curvature1, trial.period(), electrodes);
  ASSERT_EQ(lags.size(), 5u);
  ASSERT_EQ(lags1.size(), 5u);
  for (std::size_t e = 0; e < 5; ++e) {
    const double expected = expected_lag(electrodes[e].s_m);
    // Linear interpolation of a sine's zero crossing is exact to O((ω dt)³); parabola on the
    // curvature maximum ≤ 1e-4 s: 2e-3 cycles covers the 64-sample period.
    EXPECT_NEAR(core::wrap_phase(lags[e].onset_lag.mean - expected), 0.0, 1e-3);
    EXPECT_NEAR(core::wrap_phase(lags1[e].onset_lag.mean - expected), 0.0, 2e-3);
    EXPECT_EQ(lags1[e].onset_lag.n, 1);
  }
  const auto table = comparison_table(lags, &lags);
  EXPECT_NEAR(*residual_rft(table[1]), 0.0, 1e-12);
}

TEST(Electrodes, ChannelWithoutPositionIsAnInputError) {
  core::EmgRecording recording;
  recording.channels = {{"a", core::Side::left, 0.3}, {"b", core::Side::left, std::nullopt}};
  core::TrialMeta meta;
  meta.svl_m = 0.09;
  try {
    electrodes_from_recording(recording, meta, "trial.h5");
    FAIL() << "expected InputError";
  } catch (const core::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("(b)"), std::string::npos) << error.what();
  }
  recording.channels.pop_back();
  const auto electrodes = electrodes_from_recording(recording, meta, "trial.h5");
  ASSERT_EQ(electrodes.size(), 1u);
  EXPECT_NEAR(electrodes[0].s_m, 0.027, 1e-15);
}

}  // namespace
}  // namespace scincus::neuromech
