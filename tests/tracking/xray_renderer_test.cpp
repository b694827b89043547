// Synthetic x-ray renderer: determinism, truth geometry against core::BodyWave, the marker model
// and the contrast-to-noise ratio it promises.
#include <gtest/gtest.h>

#include <cmath>

#include "core/body_wave.hpp"
#include "core/error.hpp"
#include "tracking/xray_renderer.hpp"

namespace scincus::tracking {
namespace {

XraySynthOptions small_options() {
  XraySynthOptions o;
  o.frames = 20;
  o.width = 192;
  o.height = 160;
  o.markers = 6;
  return o;
}

TEST(XrayRenderer, SameSeedSameFramesOtherSeedOtherNoise) {
  const XraySynthOptions o = small_options();
  const XraySynthesis plan = plan_xray(o);
  const XrayImager a(o), b(o);
  const cv::Mat fa = a.render(plan.scenes[3], 3), fb = b.render(plan.scenes[3], 3);
  EXPECT_EQ(cv::norm(fa, fb, cv::NORM_INF), 0.0);
  XraySynthOptions other = o;
  other.seed = 2;
  const XrayImager c(other);
  EXPECT_GT(cv::norm(fa, c.render(plan.scenes[3], 3), cv::NORM_L1), 0.0);
  // Noise differs between frames of one trial too.
  EXPECT_GT(cv::norm(a.render(plan.scenes[3], 3), a.render(plan.scenes[3], 4), cv::NORM_L1), 0.0);
}

TEST(XrayRenderer, TruthFollowsTheBodyWaveMovingAtEtaTimesWaveSpeed) {
  // Reference: core::BodyWave's midline plus v_x t (v_x = eta v_w), mapped to pixels by the plan's
  // scale and origin (lab y up = image y down); no distortion.
  const XraySynthOptions o = small_options();
  const XraySynthesis plan = plan_xray(o);
  const core::BodyWave wave(o.body_length_mm * 1e-3, o.a_over_lambda, o.xi, o.f_hz);
  EXPECT_NEAR(plan.v_x_m_s, o.eta * wave.wave_speed_m_s(), 1e-15);
  const double px_per_m = plan.px_per_mm * 1e3;
  for (int k : {0, 7, 19}) {
    for (int j = 0; j < o.markers; ++j) {
      const double t = k / o.fps;
      const Eigen::Vector2d p = wave.midline(plan.marker_s_m[std::size_t(j)], t);
      EXPECT_NEAR(plan.truth_x_m(k, j), p.x() + plan.v_x_m_s * t, 1e-12);
      EXPECT_NEAR(plan.truth_y_m(k, j), p.y(), 1e-12);
      EXPECT_NEAR(plan.truth_x_px(k, j), plan.origin_px.x() + plan.truth_x_m(k, j) * px_per_m,
                  1e-9);
      EXPECT_NEAR(plan.truth_y_px(k, j), plan.origin_px.y() - plan.truth_y_m(k, j) * px_per_m,
                  1e-9);
      // The whole path stays in view with the automatic scale.
      EXPECT_GT(plan.truth_x_px(k, j), 0);
      EXPECT_LT(plan.truth_x_px(k, j), o.width - 1);
      EXPECT_GT(plan.truth_y_px(k, j), 0);
      EXPECT_LT(plan.truth_y_px(k, j), o.height - 1);
    }
  }
  // Marker 0 is the snout end: ahead (larger x) of the last marker on average.
  EXPECT_GT(plan.truth_x_m.col(0).mean(), plan.truth_x_m.col(o.markers - 1).mean());
}

TEST(XrayRenderer, MarkerProfileIntegratesToItsAnalyticArea) {
  // Reference: the radial edge profile Φ((R − r)/σ) integrates to π (R² + σ²) over the plane
  // (∫ 2π r Φ((R − r)/σ) dr), and pixel averaging preserves the integral.
  const double radius = 3.0, sigma = 0.8;
  double sum = 0.0;
  for (int y = -12; y <= 12; ++y) {
    for (int x = -12; x <= 12; ++x) sum += marker_profile(x + 0.3, y - 0.2, radius, sigma);
  }
  // 4 × 4 sub-sampling of a smooth edge: error well below 0.5 %.
  EXPECT_NEAR(sum / (M_PI * (radius * radius + sigma * sigma)), 1.0, 5e-3);
  EXPECT_NEAR(marker_profile(0, 0, radius, sigma), 1.0, 1e-3);  // Φ(2.6/0.8) ≈ 1 − 6e-4
  EXPECT_LT(marker_profile(8, 0, radius, sigma), 1e-6);
}

TEST(XrayRenderer, ContrastToNoiseRatioMatchesTheRequest) {
  // Reference: the definition, c_m · level / noise SD(level) = cnr at the body level; and the
  // empirical noise SD of a flat region matching the model within sampling error.
  XraySynthOptions o = small_options();
  o.cnr = 4.0;
  o.texture_contrast = 0.0;
  o.vignetting = 0.0;
  const XrayImager imager(o);
  const double level = o.background_dn * (1 - o.body_contrast);
  EXPECT_NEAR(imager.marker_depth() * level / imager.noise_sd_dn(level), 4.0, 1e-12);
  XrayScene empty;
  const cv::Mat frame = imager.render(empty, 0);
  cv::Scalar mean, sd;
  cv::meanStdDev(frame, mean, sd);
  const double expected_sd = std::sqrt(std::pow(imager.noise_sd_dn(o.background_dn), 2) + 1.0 / 12);
  // 30 720 pixels: the SD's relative sampling error is ~0.4 %; 3 % allows for rounding to 8 bits.
  EXPECT_NEAR(sd[0] / expected_sd, 1.0, 0.03);
  EXPECT_NEAR(mean[0], o.background_dn, 0.2);
}

TEST(XrayRenderer, RejectsOutOfRangeOptionsNamingTheFlag) {
  XraySynthOptions o = small_options();
  o.f_hz = 200;  // above Nyquist at 250 fps
  try {
    plan_xray(o);
    FAIL();
  } catch (const core::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("--frequency"), std::string::npos);
  }
  o = small_options();
  o.cnr = 100;  // the marker would have to absorb more than all the flux
  EXPECT_THROW(XrayImager{o}, core::InputError);
}

}  // namespace
}  // namespace scincus::tracking
