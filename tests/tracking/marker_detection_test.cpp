// Detection and sub-pixel localization. Reference: constructed ground truth from the synthetic
// renderer (marker centres placed at known sub-pixel positions).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "tracking/marker_detection.hpp"
#include "tracking/xray_renderer.hpp"

namespace scincus::tracking {
namespace {

XraySynthOptions flat_options(double cnr) {
  XraySynthOptions o;
  o.width = 160;
  o.height = 160;
  o.cnr = cnr;
  o.texture_contrast = 0.0;
  o.vignetting = 0.0;
  return o;
}

// A 4 × 4 grid of markers at random sub-pixel offsets, 36 px apart.
XrayScene grid_scene(std::mt19937& rng) {
  std::uniform_real_distribution<double> offset(-0.5, 0.5);
  XrayScene scene;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      scene.markers_px.emplace_back(26 + 36 * i + offset(rng), 26 + 36 * j + offset(rng));
    }
  }
  return scene;
}

struct Match {
  int found = 0;
  double sum2 = 0.0;
  int count = 0;
  double rms() const { return std::sqrt(sum2 / std::max(1, count)); }
};

void match(const std::vector<Detection>& detections, const XrayScene& scene, Match& m) {
  m.found += int(detections.size());
  for (const auto& truth : scene.markers_px) {
    double best = 1e9;
    for (const auto& d : detections) {
      best = std::min(best, std::hypot(d.x_px - truth.x(), d.y_px - truth.y()));
    }
    if (best < 3.0) {
      m.sum2 += best * best;
      ++m.count;
    }
  }
}

TEST(MarkerDetection, HighContrastMarkersToAFewHundredthsOfAPixel) {
  // At CNR 30 the Cramér–Rao bound is ~0.03 px radial; both methods must be unbiased to well
  // below the 0.1 px tolerance (no pixel-locking).
  const XraySynthOptions o = flat_options(15.0);
  const XrayImager imager(o);
  std::mt19937 rng(7);
  for (LocalizationMethod method : {LocalizationMethod::centroid, LocalizationMethod::gaussian}) {
    DetectionOptions options;
    options.method = method;
    const MarkerDetector detector(options);
    Match m;
    for (int frame = 0; frame < 3; ++frame) {
      const XrayScene scene = grid_scene(rng);
      const auto detections = detector.detect(imager.render(scene, frame));
      match(detections, scene, m);
    }
    EXPECT_EQ(m.count, 48) << to_string(method);
    EXPECT_EQ(m.found, 48) << to_string(method);
    EXPECT_LT(m.rms(), 0.1) << to_string(method);
    for (const auto& d : detector.detect(imager.render(grid_scene(rng), 9))) {
      EXPECT_GT(d.quality, 0.5f);
      EXPECT_LE(d.quality, 1.0f);
    }
  }
}

TEST(MarkerDetection, ContrastFiveNearTheCramerRaoBound) {
  // CRLB for this model ≈ 0.16 px radial at CNR 5 (bench/tracking computes it); 48 markers give
  // the RMS to ~10 %, so 0.25 px leaves room for sampling but not for a badly biased estimator.
  const XraySynthOptions o = flat_options(5.0);
  const XrayImager imager(o);
  std::mt19937 rng(11);
  const MarkerDetector detector(DetectionOptions{});
  Match m;
  for (int frame = 0; frame < 3; ++frame) {
    const XrayScene scene = grid_scene(rng);
    match(detector.detect(imager.render(scene, frame)), scene, m);
  }
  EXPECT_EQ(m.count, 48);
  EXPECT_LT(m.rms(), 0.25);
}

TEST(MarkerDetection, VeryLowContrastStillFindsMostMarkers) {
  // CNR 1.5: the matched band-pass lifts the peak to ~6 noise SDs, above the threshold of 5 for
  // most markers; localization degrades gracefully (bound ≈ 0.5 px).
  const XraySynthOptions o = flat_options(1.5);
  const XrayImager imager(o);
  std::mt19937 rng(5);
  const MarkerDetector detector(DetectionOptions{});
  Match m;
  for (int frame = 0; frame < 3; ++frame) {
    const XrayScene scene = grid_scene(rng);
    match(detector.detect(imager.render(scene, frame)), scene, m);
  }
  EXPECT_GE(m.count, 36);  // ≥ 75 % of 48
  EXPECT_LE(m.found - m.count, 3);
  EXPECT_LT(m.rms(), 1.0);
}

TEST(MarkerDetection, PureNoiseFrameGivesABoundedNumberOfFalseDetections) {
  // Gaussian noise, band-passed: the expected number of 5-SD local maxima in 160² px is ≪ 1;
  // allow 2.
  XraySynthOptions o = flat_options(5.0);
  o.width = o.height = 256;
  const XrayImager imager(o);
  const MarkerDetector detector(DetectionOptions{});
  int total = 0;
  for (int frame = 0; frame < 3; ++frame)
    total += int(detector.detect(imager.render({}, frame)).size());
  EXPECT_LE(total, 2);
}

TEST(MarkerDetection, FullSyntheticFrameFindsEveryMarker) {
  // Full synthetic frame (body, grain texture, vignetting, distortion): every rendered marker is
  // found. The static grain texture and the narrow tail under the last markers bias positions by
  // a few tenths of a pixel (measured 0.37 px RMS over 100 markers at CNR 5), so 0.7 px; the tail
  // itself yields a few candidates, which linking discards.
  XraySynthOptions o;
  o.frames = 30;
  o.distortion = 0.05;
  const XraySynthesis plan = plan_xray(o);
  const XrayImager imager(o);
  const MarkerDetector detector(DetectionOptions{});
  for (int k : {0, 29}) {
    const auto detections = detector.detect(imager.render(plan.scenes[std::size_t(k)], k));
    Match m;
    match(detections, plan.scenes[std::size_t(k)], m);
    EXPECT_EQ(m.count, o.markers);
    // The body's tapering snout and tail tip pass the threshold too (6–8 noise SDs against the
    // markers' ≥ 10); the automatic count and linking discard them (seeded_tracking_test.cpp).
    EXPECT_LE(int(detections.size()) - o.markers, 25);
    EXPECT_LT(m.rms(), 0.7);
  }
}

// A frame prepared for windowed tracking (no candidate search) must localize as the
// full preparation of the same frame does, at 3 px and at 6 px markers (full- and half-resolution
// search, so both tile paths). Reference: prepare() + search_near on the same frame.
TEST(MarkerDetection, WindowedPreparationLocalizesAsTheFullOne) {
  for (const double diameter : {3.0, 6.0}) {
    XraySynthOptions o;
    o.frames = 2;
    o.width = 256;
    o.height = 200;
    o.marker_diameter_px = diameter;
    const XraySynthesis plan = plan_xray(o);
    const XrayImager imager(o);
    const cv::Mat frame = imager.render(plan.scenes[1], 1);
    DetectionOptions options;
    options.marker_diameter_px = diameter;
    const MarkerDetector detector(options);
    const PreparedFrame full = detector.prepare(frame);
    const PreparedFrame windows = detector.prepare_windows(frame, {}, full);
    EXPECT_EQ(windows.candidates(), 0u);
    EXPECT_DOUBLE_EQ(windows.noise_sd(), full.noise_sd());
    EXPECT_DOUBLE_EQ(windows.pixel_noise(), full.pixel_noise());
    int compared = 0;
    for (const auto& m : plan.scenes[1].markers_px) {
      const auto a = detector.search_near(full, m.x() + 0.7, m.y() - 0.4, diameter, 3.0, 1);
      const auto b = detector.search_near(windows, m.x() + 0.7, m.y() - 0.4, diameter, 3.0, 1);
      ASSERT_EQ(a.size(), b.size());
      if (a.empty()) continue;
      // Equal to float rounding (below 4 px the full preparation's contrast comes from a resized
      // background, the tiles' from the same bilinear interpolation written out).
      EXPECT_NEAR(a[0].x_px, b[0].x_px, 1e-5);
      EXPECT_NEAR(a[0].y_px, b[0].y_px, 1e-5);
      EXPECT_NEAR(a[0].snr, b[0].snr, 1e-4 * std::abs(a[0].snr));
      EXPECT_LT(std::hypot(b[0].x_px - m.x(), b[0].y_px - m.y()), 1.0);
      ++compared;
    }
    EXPECT_GE(compared, int(plan.scenes[1].markers_px.size()) - 1) << diameter;
  }
}

TEST(MarkerDetection, LazyTilesEqualAFullFrameFilter) {
  // The band-pass is computed in tiles where localization reads it; whatever the order of the
  // requests, it must equal one full-frame filter of the full contrast (minus the constant
  // median). Reference: cv::sepFilter2D of the whole contrast image with the same kernel.
  XraySynthOptions o;
  o.frames = 2;
  o.width = 200;
  o.height = 150;  // not a multiple of the 16-px tile
  const XraySynthesis plan = plan_xray(o);
  const XrayImager imager(o);
  const cv::Mat frame = imager.render(plan.scenes[0], 0);
  DetectionOptions options;
  const MarkerDetector detector(options);
  const PreparedFrame lazy = detector.prepare(frame);
  // Scattered small requests first (tile edges, image corners), then everything.
  for (const cv::Rect r : {cv::Rect(0, 0, 3, 3), cv::Rect(190, 140, 10, 10),
                           cv::Rect(95, 70, 20, 9), cv::Rect(31, 15, 2, 2)}) {
    lazy.bandpass(r);
  }
  const cv::Rect all(0, 0, frame.cols, frame.rows);
  const cv::Mat bandpass = lazy.bandpass(all).clone();
  const cv::Mat contrast = lazy.contrast(all).clone();
  const double sigma = options.effective_bandpass_sigma();
  const cv::Mat kernel = cv::getGaussianKernel(2 * int(std::ceil(3 * sigma)) + 1, sigma, CV_32F);
  cv::Mat reference;
  cv::sepFilter2D(contrast, reference, CV_32F, kernel, kernel);
  const cv::Mat difference = bandpass - reference;
  double low = 0, high = 0;
  cv::minMaxLoc(difference, &low, &high);
  EXPECT_LT(high - low, 1e-6);  // a constant (the median), to float rounding
}

TEST(MarkerDetection, OptionsAreValidated) {
  DetectionOptions options;
  options.marker_diameter_px = 0.5;
  EXPECT_THROW(MarkerDetector{options}, core::InputError);
  LocalizationMethod method;
  EXPECT_TRUE(parse("gaussian", method));
  EXPECT_EQ(method, LocalizationMethod::gaussian);
  EXPECT_FALSE(parse("blob", method));
}

}  // namespace
}  // namespace scincus::tracking
