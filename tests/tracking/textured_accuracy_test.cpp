// Accuracy on textured frames: the default detector against a plain reference method on frames
// from a second renderer (tests/tracking/textured_frames.hpp, independent of the project's own:
// grain speckle of a correlation length, multiplicative vignetting, a soft body shadow,
// signal-dependent noise, optionally motion blur). Reference: the difference-of-Gaussians
// band-pass with a 3-iteration intensity-weighted centroid implemented in that header; ground
// truth: the rendered marker centres.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/tracking/textured_frames.hpp"
#include "tracking/marker_detection.hpp"

namespace scincus::tracking {
namespace {

using scincus::testing::TexturedFrameOptions;
using scincus::testing::TexturedRenderer;

struct Score {
  double sum2 = 0;
  int matched = 0, truth = 0, extra = 0;
  double rms() const { return std::sqrt(sum2 / std::max(1, matched)); }
  double missing() const { return 1.0 - double(matched) / std::max(1, truth); }
};

void add(Score& s, const std::vector<cv::Point2d>& found, const std::vector<cv::Point2d>& truth,
         double radius) {
  int hits = 0;
  for (const auto& t : truth) {
    ++s.truth;
    double best = 1e9;
    for (const auto& f : found) best = std::min(best, std::hypot(f.x - t.x, f.y - t.y));
    if (best < radius) s.sum2 += best * best, ++s.matched, ++hits;
  }
  s.extra += int(found.size()) - hits;
}

void compare(const TexturedFrameOptions& o, int frames, unsigned seed, const char* label) {
  TexturedRenderer renderer(o, seed);
  DetectionOptions options;
  options.marker_diameter_px = o.diameter_px;
  MarkerDetector detector(options);
  Score ours, reference;
  for (int k = 0; k < frames; ++k) {
    const auto frame = renderer.render();
    const PreparedFrame prepared = detector.prepare(frame.image);
    std::vector<Detection> detections = detector.detect(prepared);
    // The default spot (auto) fits its edge blur to the first frame, as the tracker does.
    if (detector.needs_profile() && detector.adapt_profile(prepared, detections)) {
      detections = detector.detect(prepared);
    }
    std::vector<cv::Point2d> found;
    for (const auto& d : detections) found.emplace_back(d.x_px, d.y_px);
    add(ours, found, frame.truth_px, 0.5 * o.diameter_px);
    add(reference, scincus::testing::dog_centroid(frame.image, o.diameter_px), frame.truth_px,
        0.5 * o.diameter_px);
  }
  std::printf(
      "%s: default %s (spot edge blur %.2f px) %.3f px RMS, %.2f %% missing, %d extra; "
      "DoG+centroid %.3f px, %.2f %% missing, %d extra\n",
      label, std::string(to_string(options.method)).c_str(), detector.edge_blur_px(), ours.rms(),
      100 * ours.missing(), ours.extra, reference.rms(), 100 * reference.missing(),
      reference.extra);
  // At least as accurate as the reference, on the same frames, and missing no more markers.
  EXPECT_LE(ours.rms(), reference.rms()) << label;
  EXPECT_LE(ours.missing(), reference.missing() + 0.005) << label;
  EXPECT_LE(ours.extra, reference.extra + frames / 10) << label;
}

TEST(TexturedAccuracy, DefaultMethodBeatsDogCentroidOnGrainVignettingAndShadow) {
  TexturedFrameOptions o;  // 256², 10 markers of 6 px, CNR 5, grain 3 % rms over 3 px
  compare(o, 30, 21, "textured, CNR 5");
}

TEST(TexturedAccuracy, DefaultMethodBeatsDogCentroidWithMotionBlur) {
  TexturedFrameOptions o;
  o.speed_px_per_frame = 3.0;  // smeared over half a diameter during the exposure
  compare(o, 30, 22, "textured + motion blur 3 px");
}

TEST(TexturedAccuracy, DefaultMethodBeatsDogCentroidOnCoarseGrain) {
  TexturedFrameOptions o;
  o.grain_length_px = 8.0;  // grain larger than a marker: a local gradient under each
  o.grain_rms = 0.04;
  compare(o, 30, 23, "coarse grain 8 px");
}

}  // namespace
}  // namespace scincus::tracking
