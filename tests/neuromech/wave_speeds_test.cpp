// Wave speeds of activation and curvature against constructed ground truth.
#include "neuromech/wave_speeds.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "tests/neuromech/ground_truth.hpp"

namespace scincus::neuromech {
namespace {

using testing::Trial;

TEST(WaveSpeeds, CurvatureWaveTravelsAtArcWavelengthTimesF) {
  // Analytic: on an inextensible travelling-wave body the curvature pattern moves along the arc at
  // v_c = Λ_s f (Λ_s = arc length of one wavelength). Onsets placed at lag(s) = a + b s cycles
  // move at v_E = 1 / (1/v_c + b T). The events' timing error (≤ 1e-4 s) over ≈ 0.07 m of
  // electrodes and ≈ 0.15 s of travel bounds the relative error by ≈ 1e-3; allow 5e-3.
  const Trial trial;
  const auto field = trial.curvature();
  const double v_c = trial.wave.arc_per_wavelength() * trial.wave.lambda_m() * trial.f_hz;
  const double b_per_m = -2.0;  // cycles per metre: the activation runs ahead toward the tail
  std::vector<Electrode> electrodes;
  core::BurstTable bursts;
  int c = 0;
  for (double svl : {0.3, 0.5, 0.7, 0.9, 1.1}) {
    const double s = svl * trial.svl_m;
    electrodes.push_back({c, "e", svl, s, core::Side::left});
    for (double t : max_convexity_times(field, s, core::Side::left, trial.period())) {
      core::Burst burst;
      burst.channel = c;
      burst.onset_s =
          trial.exact_max_convex(s, core::Side::left, t) + (0.2 + b_per_m * s) * trial.period();
      burst.offset_s = burst.onset_s + 0.05;
      bursts.push_back(burst);
    }
    ++c;
  }
  const auto lags = measure_phase_lags(field, trial.period(), electrodes, bursts, {});
  const auto speeds = estimate_wave_speeds(lags, trial.period());
  const double v_e = 1.0 / (1.0 / v_c + b_per_m * trial.period());
  EXPECT_NEAR(speeds.curvature.speed_m_s.value / v_c, 1.0, 5e-3);
  EXPECT_NEAR(speeds.emg.speed_m_s.value / v_e, 1.0, 5e-3);
  EXPECT_NEAR(speeds.ratio.value, v_e / v_c, 5e-3 * v_e / v_c);
  EXPECT_GT(speeds.ratio.value, 1.0);
  EXPECT_EQ(speeds.emg.electrode_positions_s_m.size(), 5u);
  for (double r : speeds.curvature.residuals_s) EXPECT_LT(std::abs(r), 1e-3);
}

TEST(WaveSpeeds, EventsAcrossCycleBoundariesAreUnwrapped) {
  // Constructed: events t = s / v + k T for several k, positions spanning 0.8 cycles of travel;
  // the fit must recover v exactly (no noise) whatever cycle each event falls in.
  const double T = 0.25, v = 0.4;
  std::vector<double> positions;
  std::vector<std::vector<double>> times;
  for (int e = 0; e < 6; ++e) {
    const double s = 0.02 * e;
    positions.push_back(s);
    times.push_back({});
    for (int k = -1; k <= 3; ++k) times.back().push_back(s / v + k * T + 0.1);
  }
  const auto fit = regress_event_times(positions, times, T, "test");
  EXPECT_NEAR(fit.speed_m_s.value, v, 1e-9);
  EXPECT_EQ(fit.n_points, 30);
  EXPECT_THROW(regress_event_times({0.1}, {{0.2}}, T, "single"), core::SolveError);
}

}  // namespace
}  // namespace scincus::neuromech
