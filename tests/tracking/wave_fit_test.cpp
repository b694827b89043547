// Wave fit against constructed ground truth: marker tracks generated analytically from
// core::BodyWave (an exact travelling sine on an inextensible body) moving forward at η v_w,
// rotated to a heading, plus Gaussian noise (tests/tracking/synthetic_wave.hpp).
#include "tracking/wave_fit.hpp"

#include <cmath>

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "tests/tracking/synthetic_wave.hpp"

namespace scincus::tracking {
namespace {

using testing::make_tracks;
using testing::SyntheticWave;
using testing::truth_of;

void expect_relative(double value, double truth, double tolerance, const char* what) {
  EXPECT_NEAR(value / truth, 1.0, tolerance) << what << " = " << value << ", truth " << truth;
}

// The accuracy case: 2 s at 250 fps, 10 markers, 0.05 mm noise on a 100 mm body
// (≈ 0.5 px at 10 px/mm). Requirement: A, λ, f within 1 %, η within 0.02.
TEST(WaveFit, RecoversConstructedTruth) {
  SyntheticWave spec;
  const auto truth = truth_of(spec);
  const WaveFit fit = fit_wave(make_tracks(spec));
  ASSERT_TRUE(fit.ok()) << fit.message;
  expect_relative(fit.wave.amplitude_m.value, truth.amplitude_m, 0.01, "A");
  expect_relative(fit.wave.lambda_m.value, truth.lambda_m, 0.01, "lambda");
  expect_relative(fit.wave.f_hz.value, truth.f_hz, 0.01, "f");
  EXPECT_NEAR(fit.wave.eta.value, truth.eta, 0.02);
  expect_relative(fit.wave.v_x_m_s.value, truth.v_x_m_s, 0.01, "v_x");
  expect_relative(fit.wave.a_over_lambda.value, truth.a_over_lambda, 0.01, "A/lambda");
  EXPECT_GT(fit.wave.r2, 0.99);
  EXPECT_EQ(fit.wave.frames, 500);
  EXPECT_EQ(fit.wave.markers, 10);
  EXPECT_NEAR(fit.heading_rad, spec.heading_rad, 1e-3);
  ASSERT_TRUE(fit.standard_errors_ok) << fit.message;
  // The standard errors are of the size the noise implies: the errors lie within 5 se.
  EXPECT_LT(std::abs(fit.wave.amplitude_m.value - truth.amplitude_m), 5 * fit.wave.amplitude_m.se);
  EXPECT_LT(std::abs(fit.wave.lambda_m.value - truth.lambda_m), 5 * fit.wave.lambda_m.se);
  EXPECT_LT(std::abs(fit.wave.f_hz.value - truth.f_hz), 5 * fit.wave.f_hz.se);
  EXPECT_EQ(fit.r2_per_frame.size(), 500u);
  for (double r2 : fit.r2_per_frame) EXPECT_GT(r2, 0.95);
  EXPECT_FALSE(fit.message.empty());
}

// Noise-free data: the model is the generator's curve, so the fit is exact up to the forward speed,
// which is estimated (with its wobble harmonics) at the FFT's f before the solve; its residual
// error δv shifts f by δv/λ, a few parts in 10⁶ here.
TEST(WaveFit, ExactWithoutNoise) {
  SyntheticWave spec;
  spec.noise_m = 0.0;
  spec.frames = 300;
  const auto truth = truth_of(spec);
  const WaveFit fit = fit_wave(make_tracks(spec));
  ASSERT_TRUE(fit.ok()) << fit.message;
  expect_relative(fit.wave.amplitude_m.value, truth.amplitude_m, 1e-5, "A");
  expect_relative(fit.wave.lambda_m.value, truth.lambda_m, 1e-5, "lambda");
  expect_relative(fit.wave.f_hz.value, truth.f_hz, 1e-5, "f");
  EXPECT_NEAR(fit.wave.eta.value, truth.eta, 1e-5);
}

// Outlying points (a mislinked marker for 20 frames, 5 mm off) do not pull the robust fit.
TEST(WaveFit, RobustToOutliers) {
  SyntheticWave spec;
  auto tracks = make_tracks(spec);
  for (int f = 100; f < 120; ++f) tracks.y_m(f, 4) += 0.005;
  const auto truth = truth_of(spec);
  const WaveFit fit = fit_wave(tracks);
  ASSERT_TRUE(fit.ok()) << fit.message;
  expect_relative(fit.wave.amplitude_m.value, truth.amplitude_m, 0.01, "A");
  expect_relative(fit.wave.lambda_m.value, truth.lambda_m, 0.01, "lambda");
  expect_relative(fit.wave.f_hz.value, truth.f_hz, 0.01, "f");
}

// Missing points (NaN) are skipped; no NaN reaches the outputs unflagged.
TEST(WaveFit, MissingPointsNeverReachOutputs) {
  SyntheticWave spec;
  auto tracks = make_tracks(spec);
  for (int f = 0; f < tracks.frames(); f += 7) {
    tracks.x_m(f, f % 10) = std::nan("");
    tracks.y_m(f, f % 10) = std::nan("");
  }
  for (int f = 200; f < 205; ++f)
    for (int m = 0; m < 10; ++m) tracks.x_m(f, m) = tracks.y_m(f, m) = std::nan("");
  const WaveFit fit = fit_wave(tracks);
  ASSERT_TRUE(fit.ok()) << fit.message;
  const auto& w = fit.wave;
  for (const auto* e :
       {&w.amplitude_m, &w.lambda_m, &w.f_hz, &w.v_w_m_s, &w.v_x_m_s, &w.eta, &w.a_over_lambda}) {
    EXPECT_TRUE(std::isfinite(e->value));
    EXPECT_TRUE(std::isfinite(e->se));
  }
  EXPECT_TRUE(std::isfinite(w.r2));
  // The five empty frames have no per-frame R²: NaN there, and only there.
  int nan_frames = 0;
  for (double r2 : fit.r2_per_frame) nan_frames += std::isnan(r2);
  EXPECT_EQ(nan_frames, 5);
  EXPECT_TRUE(std::isnan(fit.r2_per_frame[202]));
}

// Standard errors switched off: every se is NaN and the message says so (flagged, not silent).
TEST(WaveFit, StandardErrorsOffAreFlagged) {
  SyntheticWave spec;
  spec.frames = 300;
  WaveFitOptions options;
  options.standard_errors = false;
  const WaveFit fit = fit_wave(make_tracks(spec), options);
  ASSERT_TRUE(fit.ok());
  EXPECT_FALSE(fit.standard_errors_ok);
  EXPECT_TRUE(std::isnan(fit.wave.f_hz.se));
  EXPECT_NE(fit.message.find("standard errors not requested"), std::string::npos);
}

// A body spanning half a wavelength (ξ = 0.5 over the whole body): λ is still determined (the
// refusal threshold is a third), and the fit reaches the truth within its standard errors.
TEST(WaveFit, HalfWavelengthVisibleConvergesOrRefuses) {
  SyntheticWave spec;
  spec.xi = 0.5;
  spec.first_s_fraction = 0.0;
  spec.last_s_fraction = 1.0;
  const auto truth = truth_of(spec);
  const WaveFit fit = fit_wave(make_tracks(spec));
  ASSERT_TRUE(fit.ok()) << fit.message;
  expect_relative(fit.wave.lambda_m.value, truth.lambda_m, 0.01, "lambda");
  expect_relative(fit.wave.f_hz.value, truth.f_hz, 0.01, "f");
}

// A quarter of a wavelength visible: λ is not determined, and the fit refuses, naming it.
TEST(WaveFit, QuarterWavelengthRefuses) {
  SyntheticWave spec;
  spec.xi = 0.25;
  spec.first_s_fraction = 0.0;
  spec.last_s_fraction = 1.0;
  try {
    fit_wave(make_tracks(spec), {}, "trial.h5");
    FAIL() << "expected a refusal";
  } catch (const core::SolveError& error) {
    EXPECT_EQ(error.field(), "lambda");
    EXPECT_NE(std::string(error.what()).find("wavelength"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("trial.h5"), std::string::npos);
  }
}

// Fewer than two cycles of data: f is not determined, refusal naming f.
TEST(WaveFit, TooFewCyclesRefuses) {
  SyntheticWave spec;
  spec.frames = 150;  // 0.6 s at 2 Hz = 1.2 cycles
  try {
    fit_wave(make_tracks(spec));
    FAIL() << "expected a refusal";
  } catch (const core::SolveError& error) {
    EXPECT_EQ(error.field(), "f");
    EXPECT_NE(std::string(error.what()).find("cycles"), std::string::npos) << error.what();
  }
}

// f close to the Nyquist limit: 40 Hz sampled at 100 fps (0.8 of Nyquist) is still fitted; at
// 49 Hz (0.98 of Nyquist) the fit refuses.
TEST(WaveFit, NearNyquist) {
  SyntheticWave spec;
  spec.fps = 100.0;
  spec.frames = 200;
  spec.f_hz = 40.0;
  spec.noise_m = 2e-5;
  const auto truth = truth_of(spec);
  const WaveFit fit = fit_wave(make_tracks(spec));
  ASSERT_TRUE(fit.ok()) << fit.message;
  expect_relative(fit.wave.f_hz.value, truth.f_hz, 0.01, "f");
  expect_relative(fit.wave.lambda_m.value, truth.lambda_m, 0.01, "lambda");
  expect_relative(fit.wave.amplitude_m.value, truth.amplitude_m, 0.01, "A");

  spec.f_hz = 49.0;
  EXPECT_THROW(fit_wave(make_tracks(spec)), core::SolveError);
}

// A deliberately bad initial guess (f 40 % high, λ halved): either the fit reaches the truth or
// it reports a failure through its termination; never a silent wrong answer with converged.
TEST(WaveFit, BadInitialGuessConvergesOrReportsFailure) {
  SyntheticWave spec;
  const auto truth = truth_of(spec);
  WaveFitOptions options;
  options.initial_f_hz = 1.4 * truth.f_hz;
  options.initial_lambda_m = 0.5 * truth.lambda_m;
  options.min_r2 = 0.9;
  WaveFit fit;
  try {
    fit = fit_wave(make_tracks(spec), options);
  } catch (const core::SolveError& error) {
    SUCCEED() << "refused: " << error.what();
    return;
  }
  EXPECT_FALSE(fit.message.empty());
  if (fit.ok()) {
    expect_relative(fit.wave.f_hz.value, truth.f_hz, 0.01, "f");
    expect_relative(fit.wave.lambda_m.value, truth.lambda_m, 0.01, "lambda");
  } else {
    EXPECT_NE(fit.termination, WaveFit::Termination::converged);
  }
}

// A wave travelling the other way (tail to snout) is reported with f < 0, not forced forward.
TEST(WaveFit, SnoutwardWaveHasNegativeF) {
  SyntheticWave spec;
  auto tracks = make_tracks(spec);
  // Reverse time: the same shapes played backward travel snoutward.
  auto reversed = tracks;
  for (int f = 0; f < tracks.frames(); ++f) {
    reversed.x_m.row(f) = tracks.x_m.row(tracks.frames() - 1 - f);
    reversed.y_m.row(f) = tracks.y_m.row(tracks.frames() - 1 - f);
  }
  const auto truth = truth_of(spec);
  const WaveFit fit = fit_wave(reversed);
  ASSERT_TRUE(fit.ok()) << fit.message;
  EXPECT_NEAR(fit.wave.f_hz.value, -truth.f_hz, 0.01 * truth.f_hz);
  expect_relative(fit.wave.lambda_m.value, truth.lambda_m, 0.01, "lambda");
}

TEST(WaveFit, TimeWindowSelectsFrames) {
  SyntheticWave spec;
  spec.time_offset_s = 10.0;
  WaveFitOptions options;
  options.start_s = 10.5;
  options.end_s = 11.5;
  const WaveFit fit = fit_wave(make_tracks(spec), options);
  ASSERT_TRUE(fit.ok()) << fit.message;
  EXPECT_EQ(fit.wave.frames, 251);
  EXPECT_NEAR(fit.times_s.front(), 10.5, 1e-9);
}

TEST(WaveFit, BadOptionsNameTheField) {
  WaveFitOptions options;
  options.loss_scale_sigma = -1.0;
  try {
    options.validate();
    FAIL();
  } catch (const core::InputError& error) {
    EXPECT_EQ(error.field(), "loss_scale_sigma");
  }
}

TEST(WaveFit, TooFewMarkersRefuses) {
  SyntheticWave spec;
  spec.markers = 2;
  EXPECT_THROW(fit_wave(make_tracks(spec)), core::SolveError);
}

}  // namespace
}  // namespace scincus::tracking

#include "tracking/wave_residual.hpp"

namespace scincus::tracking {
namespace {

// The analytic Jacobian of the cost function against central finite differences, with and
// without the robust loss (inlying and outlying residuals both) and the per-frame offset.
// Tolerance: central differences with step 1e-7 of a smooth function of O(1e-2) values are
// accurate to ~1e-8 relative to the largest entry.
TEST(WaveResidual, JacobianMatchesFiniteDifferences) {
  const ceres::HuberLoss huber(0.002);
  const ceres::CauchyLoss cauchy(0.002);
  for (const ceres::LossFunction* loss : {static_cast<const ceres::LossFunction*>(nullptr),
                                          static_cast<const ceres::LossFunction*>(&huber),
                                          static_cast<const ceres::LossFunction*>(&cauchy)}) {
    for (bool with_offset : {true, false}) {
      const FrameWaveResidual cost(0.37, {-0.03, 0.0, 0.021, 0.05}, {0.004, -0.012, 0.02, 0.0},
                                   with_offset, loss);
      double globals[4] = {0.012, 0.08, 2.1, 0.4};
      double offset[1] = {0.001};
      const double* parameters[2] = {globals, offset};
      double residuals[4], plus[4], minus[4], jacobian_globals[16], jacobian_offset[4];
      double* jacobians[2] = {jacobian_globals, jacobian_offset};
      ASSERT_TRUE(cost.Evaluate(parameters, residuals, jacobians));
      for (int block = 0; block < (with_offset ? 2 : 1); ++block) {
        const int size = block == 0 ? 4 : 1;
        double* values = block == 0 ? globals : offset;
        for (int k = 0; k < size; ++k) {
          const double saved = values[k];
          const double step = 1e-7 * std::max(1e-3, std::abs(saved));
          values[k] = saved + step;
          cost.Evaluate(parameters, plus, nullptr);
          values[k] = saved - step;
          cost.Evaluate(parameters, minus, nullptr);
          values[k] = saved;
          for (int i = 0; i < 4; ++i) {
            const double numeric = (plus[i] - minus[i]) / (2 * step);
            const double analytic = block == 0 ? jacobian_globals[4 * i + k] : jacobian_offset[i];
            EXPECT_NEAR(analytic, numeric, 1e-6 * (1.0 + std::abs(numeric)))
                << "block " << block << " parameter " << k << " residual " << i;
          }
        }
      }
    }
  }
}

// The projected cost (per-frame offset eliminated): its Jacobian is the total derivative, so it
// must match central differences of its own residuals (which re-solve the offset), with and
// without robust losses and with one outlying marker; and its offset must minimize the frame's
// robust cost (checked against a dense scan of c).
TEST(WaveResidual, ProjectedJacobianMatchesFiniteDifferences) {
  const ceres::HuberLoss huber(0.002);
  const ceres::CauchyLoss cauchy(0.002);
  // A Huber scale far above every residual: all inlying, so the offset takes the fast path (the
  // frame's mean) and must equal the no-loss offset exactly as well as pass the checks below.
  const ceres::HuberLoss huber_wide(1.0);
  const std::vector<double> X = {-0.03, -0.01, 0.0, 0.021, 0.05};
  const std::vector<double> Y = {0.004, -0.012, 0.02, 0.0, 0.009};  // the third outlying
  {
    double globals[4] = {0.012, 0.08, 2.1, 0.4};
    const ProjectedFrameWaveResidual plain(0.37, X, Y, nullptr), wide(0.37, X, Y, &huber_wide);
    EXPECT_DOUBLE_EQ(wide.offset(globals), plain.offset(globals));
  }
  for (const ceres::LossFunction* loss : {static_cast<const ceres::LossFunction*>(nullptr),
                                          static_cast<const ceres::LossFunction*>(&huber),
                                          static_cast<const ceres::LossFunction*>(&cauchy),
                                          static_cast<const ceres::LossFunction*>(&huber_wide)}) {
    const ProjectedFrameWaveResidual cost(0.37, X, Y, loss);
    double globals[4] = {0.012, 0.08, 2.1, 0.4};
    const double* parameters[1] = {globals};
    double residuals[5], plus[5], minus[5], jacobian[20];
    double* jacobians[1] = {jacobian};
    ASSERT_TRUE(cost.Evaluate(parameters, residuals, jacobians));
    for (int k = 0; k < 4; ++k) {
      const double saved = globals[k];
      const double step = 1e-7 * std::max(1e-3, std::abs(saved));
      globals[k] = saved + step;
      cost.Evaluate(parameters, plus, nullptr);
      globals[k] = saved - step;
      cost.Evaluate(parameters, minus, nullptr);
      globals[k] = saved;
      for (int i = 0; i < 5; ++i) {
        const double numeric = (plus[i] - minus[i]) / (2 * step);
        EXPECT_NEAR(jacobian[4 * i + k], numeric, 1e-5 * (1.0 + std::abs(numeric)))
            << "parameter " << k << " residual " << i;
      }
    }
    // The offset minimizes ½ Σ ρ(r²) over a scan of c around it.
    auto frame_cost = [&](double c) {
      double sum = 0.0;
      for (std::size_t i = 0; i < X.size(); ++i) {
        const double r =
            globals[0] *
                std::sin(core::kTwoPi * (X[i] / globals[1] + globals[2] * 0.37) + globals[3]) +
            c - Y[i];
        double rho[3] = {r * r, 1.0, 0.0};
        if (loss) loss->Evaluate(r * r, rho);
        sum += rho[0];
      }
      return sum;
    };
    const double best = cost.offset(globals);
    for (int s = -50; s <= 50; ++s) {
      if (s == 0) continue;
      EXPECT_GE(frame_cost(best + 1e-4 * s), frame_cost(best) - 1e-15) << "offset step " << s;
    }
  }
}

}  // namespace
}  // namespace scincus::tracking
