// Phase lags end to end through analysis::analyze_trial on coherent trials whose midline is not
// core::BodyWave, and whose EMG is not made by emg/synth:
//   - marker tracks of the fixed-head sine and of the tail-growing wave
//     (tests/neuromech/midline_families.hpp) with 0.3 px of tracking noise;
//   - EMG written here: per channel, white baseline noise, a DC offset and 50 Hz hum with a
//     harmonic, and bursts of band-limited noise (muscle_carrier) under an asymmetric
//     raised-cosine envelope (4 ms rise, 7 ms fall) with log-normal amplitudes, each starting a
//     known lag after the exact maximal convexity on the electrode's side (golden-section search
//     on the family's closed-form curvature).
// The pipeline runs with its defaults (wave fit, curvature estimator "auto", hum removal, burst
// detection, cycles, lags, wave speeds); the truth is the constructed lag and v_EMG/v_curvature
// from the exact events.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/pipeline.hpp"
#include "core/phase.hpp"
#include "core/trial_file.hpp"
#include "tests/neuromech/midline_families.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::analysis {
namespace {

using neuromech::testing::Family;
using neuromech::testing::Midline;

constexpr double kSvl = 0.09;  // m, of the 0.16 m body
constexpr double kFps = 250.0;
constexpr double kDuration = 6.4;  // s: 16 cycles at 2.5 Hz
constexpr double kQuiet = 1.0;     // s of rest before the first burst (the rest window)
constexpr double kFs = 4000.0;
constexpr double kNoiseM = 0.3 / 4.0 * 1e-3;  // 0.3 px at 4 px/mm
const std::vector<double> kElectrodesSvl = {0.3, 0.5, 0.7, 0.9, 1.1};

double true_lag(double s_svl) {
  return 0.15 - 0.3 * (s_svl - 0.3);
}  // cycles

struct CoherentTrial {
  Midline midline;
  std::vector<std::vector<double>> crests;  // exact crest times per electrode (right side)
};

// Raised-cosine edge: 0 at x ≤ 0, 1 at x ≥ 1.
double edge(double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return 0.5 - 0.5 * std::cos(std::numbers::pi * x);
}

// Muscle activity: white noise through two one-pole low-passes (450 Hz, then 40 Hz) and the
// difference taken, a band-pass with most of its power at 40–450 Hz like surface EMG, scaled to
// unit variance. The baseline is white over the whole 0–2 kHz band (amplifier noise), and the SNR
// is the ratio of the two powers over the whole band, the convention of the project's other EMG
// generators. (Within the detector's 20–450 Hz band the muscle stands ≈ 6 dB higher: most of the
// white baseline lies above 450 Hz.)
std::vector<double> muscle_carrier(std::size_t n, std::mt19937_64& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double a_fast = std::exp(-2.0 * std::numbers::pi * 450.0 / kFs);
  const double a_slow = std::exp(-2.0 * std::numbers::pi * 40.0 / kFs);
  std::vector<double> out(n);
  double fast = 0.0, slow = 0.0, power = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    fast = a_fast * fast + (1.0 - a_fast) * gauss(rng);
    slow = a_slow * slow + (1.0 - a_slow) * fast;
    out[i] = fast - slow;
    power += out[i] * out[i];
  }
  const double scale = 1.0 / std::sqrt(power / double(n));
  for (double& v : out) v *= scale;
  return out;
}

// Writes trial.h5 (meta, tracks, EMG with electrode positions) and returns the construction.
CoherentTrial write_trial(const std::filesystem::path& path, Family family, double snr_db,
                          unsigned seed) {
  CoherentTrial trial;
  Midline& m = trial.midline;
  m.family = family;
  m.a_over_lambda = family == Family::growing ? 0.15 : 0.3;
  m.tail_a_over_lambda = 0.3;
  m.prepare();
  const double T = m.period();
  const auto marker_s = neuromech::testing::marker_positions(m, 10);

  core::EmgRecording emg;
  emg.units = "uV";
  emg.fs_hz = kFs;
  const auto samples = Eigen::Index(std::lround(kDuration * kFs));
  emg.samples = core::RowMatrix::Zero(Eigen::Index(kElectrodesSvl.size()), samples);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double plateau = std::pow(10.0, snr_db / 20.0);  // burst RMS over baseline RMS
  for (std::size_t c = 0; c < kElectrodesSvl.size(); ++c) {
    const double svl = kElectrodesSvl[c];
    emg.channels.push_back({"e" + std::to_string(c), core::Side::right, svl});
    trial.crests.push_back(
        neuromech::testing::exact_crests(m, svl * kSvl, core::Side::right, 0.0, kDuration));
    std::vector<double> envelope(std::size_t(samples), 0.0);
    for (double crest : trial.crests.back()) {
      const double onset = crest + true_lag(svl) * T, offset = onset + 0.3 * T;
      if (onset < kQuiet || offset > kDuration) continue;
      const double amplitude = plateau * std::exp(0.2 * gauss(rng));
      for (auto i = Eigen::Index(onset * kFs); i < samples && double(i) / kFs < offset + 0.01;
           ++i) {
        const double t = double(i) / kFs;
        envelope[std::size_t(i)] =
            amplitude * edge((t - onset) / 0.004) * edge((offset - t) / 0.007);
      }
    }
    const std::vector<double> carrier = muscle_carrier(std::size_t(samples), rng);
    const double dc = 80.0 * (uniform(rng) - 0.5),
                 hum_phase = 2.0 * std::numbers::pi * uniform(rng);
    for (Eigen::Index i = 0; i < samples; ++i) {
      const double t = double(i) / kFs;
      const double hum = 2.0 * std::sin(2.0 * std::numbers::pi * 50.0 * t + hum_phase) +
                         0.8 * std::sin(2.0 * std::numbers::pi * 150.0 * t + 2.0 * hum_phase);
      emg.samples(Eigen::Index(c), i) =
          dc + hum + gauss(rng) + envelope[std::size_t(i)] * carrier[std::size_t(i)];
    }
  }

  core::TrialOutput output(path, /*keep_existing=*/false);
  core::TrialMeta meta;
  meta.animal = "coherent";
  meta.trial = neuromech::testing::family_name(family);
  meta.svl_m = kSvl;
  meta.body_length_m = m.length_m;
  meta.depth_m = 0.02;
  core::write_meta(output.file(), meta);
  core::write_tracks(output.file(), m.tracks(marker_s, kFps, kDuration, kNoiseM, seed + 1));
  core::write_emg(output.file(), emg);
  output.commit();
  return trial;
}

double true_speed_ratio(const CoherentTrial& trial) {
  std::vector<neuromech::testing::ElectrodeEvents> events;
  for (std::size_t e = 0; e < kElectrodesSvl.size(); ++e) {
    events.push_back({kElectrodesSvl[e] * kSvl, trial.crests[e], true_lag(kElectrodesSvl[e]), 0.0});
  }
  return neuromech::testing::true_speed_ratio(events, trial.midline.period());
}

// min_cycles: of the 13 bursts each electrode gets after the quiet start, how many must be matched;
// over the trial's five electrodes at most 2 % may be missed (1 of 65). At 3 dB the envelope
// threshold alone missed 6 of 130; with hysteresis (emg/hysteresis_extent.hpp) 1, whose envelope
// crosses the threshold only for 6.5 ms. A per-electrode bound of 13 would allow no miss at all, a
// stricter rule than the 2 % target; the trial total is that rule.
void check(Family family, double snr_db, double lag_tolerance, int min_cycles, unsigned seed) {
  testing::TempDir dir;
  const CoherentTrial trial = write_trial(dir / "trial.h5", family, snr_db, seed);
  AnalysisConfig config;
  config.analysis.rft = false;
  config.analysis.sweep = false;
  config.curvature.marker_positions_s_m = neuromech::testing::marker_positions(trial.midline, 10);
  const auto outcome = analyze_trial(dir / "trial.h5", config, dir / "report");
  const auto& summary = outcome.summary;
  const std::string label = std::string(neuromech::testing::family_name(family)) + " " +
                            std::to_string(int(snr_db)) + " dB";
  ASSERT_EQ(summary["curvature_representation"]["chosen"], "graph") << label;
  const auto& electrodes = summary["electrodes"];
  ASSERT_EQ(electrodes.size(), kElectrodesSvl.size()) << summary.dump(2);
  int matched = 0;
  for (const auto& e : electrodes) {
    const double s_svl = e["s_svl"].get<double>();
    ASSERT_TRUE(e["measured_lag_mean"].is_number()) << label << " " << e.dump();
    const double lag = e["measured_lag_mean"].get<double>(), truth = true_lag(s_svl);
    std::printf(
        "%s s %.2f SVL: lag %+.4f (truth %+.4f, error %+.4f) SD %.4f n %d CI [%+.4f, "
        "%+.4f]\n",
        label.c_str(), s_svl, lag, truth, core::wrap_phase(lag - truth),
        e["measured_lag_sd"].get<double>(), e["n_cycles"].get<int>(),
        e["measured_lag_ci95_low"].get<double>(), e["measured_lag_ci95_high"].get<double>());
    EXPECT_NEAR(core::wrap_phase(lag - truth), 0.0, lag_tolerance) << label << " " << s_svl;
    EXPECT_GE(e["n_cycles"].get<int>(), min_cycles) << label;
    matched += e["n_cycles"].get<int>();
    EXPECT_LE(e["measured_lag_ci95_low"].get<double>(), lag);
    EXPECT_GE(e["measured_lag_ci95_high"].get<double>(), lag);
  }
  const int bursts = 13 * int(kElectrodesSvl.size());
  EXPECT_LE(double(bursts - matched), 0.02 * bursts)
      << label << ": " << matched << " of " << bursts;
  // The figure draws each mean's bootstrap interval: the block of the figure's data file holds the
  // JSON's interval at every electrode (x, mean, low, high).
  const std::string data =
      testing::read_file(dir / "report" / "figures" / "phase_lag_vs_position.dat");
  const auto block = data.find("# bootstrap 95 % interval of the mean\n");
  ASSERT_NE(block, std::string::npos) << data;
  std::istringstream rows(
      data.substr(block + std::string("# bootstrap 95 % interval of the mean\n").size()));
  for (const auto& e : electrodes) {
    double x = 0, mean = 0, low = 0, high = 0;
    ASSERT_TRUE(rows >> x >> mean >> low >> high) << data;
    EXPECT_NEAR(x, e["s_svl"].get<double>(), 1e-9);
    EXPECT_NEAR(low, e["measured_lag_ci95_low"].get<double>(), 1e-6);
    EXPECT_NEAR(high, e["measured_lag_ci95_high"].get<double>(), 1e-6);
  }
  const double ratio = summary["v_emg_over_v_curvature"].get<double>();
  const double truth = true_speed_ratio(trial);
  std::printf("%s v_EMG/v_curvature %.4f (truth %.4f, %+.2f %%)\n", label.c_str(), ratio, truth,
              100.0 * (ratio / truth - 1.0));
  EXPECT_NEAR(ratio / truth, 1.0, 0.03) << label;
}

TEST(CoherentTrial, FixedHeadSineLagsAt12And3Db) {
  // Requirement: every electrode's mean lag within 0.01 cycles of the truth at 12 dB and within
  // 0.03 at 3 dB; v_EMG/v_curvature within 3 %.
  check(Family::fixed_head, 12.0, 0.01, 13, 21);
  check(Family::fixed_head, 3.0, 0.03, 12, 22);
}

TEST(CoherentTrial, TailGrowingWaveLagsAt12And3Db) {
  check(Family::growing, 12.0, 0.01, 13, 31);
  check(Family::growing, 3.0, 0.03, 12, 32);
}

}  // namespace
}  // namespace scincus::analysis
