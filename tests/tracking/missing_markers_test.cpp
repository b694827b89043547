// Honest failure: asked for more markers than a video shows, tracking reports the shortfall
// (detected_fraction against the number requested, a report naming the markers and frames)
// instead of filling the request with things that are not markers; --strict makes it an error.
// Reference: constructed ground truth (the renderer's marker positions; frames written here).
#include <gtest/gtest.h>

#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error.hpp"
#include "tests/support/test_support.hpp"
#include "tracking/video_input.hpp"
#include "tracking/video_tracking.hpp"
#include "tracking/xray_renderer.hpp"

namespace scincus::tracking {
namespace {

using scincus::testing::TempDir;

// 16 frames, 256 × 224, 6 markers, CNR 6; in frames 8–10 marker 2 is not rendered. No body
// shadow: the renderer's tapered snout and tail tip, about a marker wide, score as marker-like
// at this scale (a known limit of the model, see docs/tracking.md) and would be counted.
XraySynthesis write_trial(const TempDir& dir) {
  XraySynthOptions o;
  o.frames = 16;
  o.width = 256;
  o.height = 224;
  o.markers = 6;
  o.f_hz = 3.0;
  o.cnr = 6.0;
  o.seed = 8;
  o.body_contrast = 0.0;
  XraySynthesis plan = plan_xray(o);
  const XrayImager imager(o);
  for (int k = 0; k < o.frames; ++k) {
    XrayScene scene = plan.scenes[std::size_t(k)];
    if (k >= 8 && k <= 10) scene.markers_px.erase(scene.markers_px.begin() + 2);
    cv::imwrite((dir.path() / fmt::format("{:03d}.png", k)).string(), imager.render(scene, k));
  }
  return plan;
}

TEST(MissingMarkers, ShortfallIsReportedNotFilled) {
  TempDir dir;
  const XraySynthesis plan = write_trial(dir);
  VideoTrackingOptions options;
  options.markers = 8;  // two more than the video shows
  VideoReader reader(dir.path());
  const VideoTrackingResult result = track_video(reader, options);
  EXPECT_EQ(result.markers_requested, 8);
  ASSERT_EQ(result.tracks.markers(), 6);  // the six markers, no filler
  // Every track is on a rendered marker wherever it is present.
  int present = 0;
  for (int k = 0; k < result.tracks.frames(); ++k) {
    for (int j = 0; j < 6; ++j) {
      const double x = result.tracks.x_px(k, j), y = result.tracks.y_px(k, j);
      if (!std::isfinite(x)) continue;
      ++present;
      double best = 1e9;
      for (int i = 0; i < 6; ++i) {
        best = std::min(best, std::hypot(x - plan.truth_x_px(k, i), y - plan.truth_y_px(k, i)));
      }
      EXPECT_LT(best, 1.0) << "frame " << k << " track " << j;
    }
  }
  // 16 × 6 entries less marker 2's three frames, over the 16 × 8 requested.
  EXPECT_EQ(present, 16 * 6 - 3);
  EXPECT_NEAR(result.detected_fraction, (16.0 * 6 - 3) / (16.0 * 8), 1e-12);
  ASSERT_TRUE(result.missing_report.has_value());
  const std::string& report = *result.missing_report;
  EXPECT_NE(report.find("2 of the 8 requested markers were never found"), std::string::npos)
      << report;
  EXPECT_NE(report.find("missing in frames 8–10"), std::string::npos) << report;
  EXPECT_EQ(result.termination, core::Termination::poor_fit);
  EXPECT_EQ(result.message, report);
}

TEST(MissingMarkers, StrictMakesTheShortfallAnError) {
  TempDir dir;
  write_trial(dir);
  VideoTrackingOptions options;
  options.markers = 6;
  options.strict = true;
  VideoReader reader(dir.path());
  // Six markers exist, but marker 2 is absent from frames 8–10.
  try {
    track_video(reader, options);
    FAIL() << "a marker missing from three frames passed --strict";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "--strict");
    EXPECT_NE(e.value().find("frames 8–10"), std::string::npos) << e.value();
  }
}

TEST(MissingMarkers, AllPresentMeansNoReport) {
  TempDir dir;
  XraySynthOptions o;
  o.frames = 6;
  o.width = 256;
  o.height = 224;
  o.markers = 5;
  o.cnr = 8.0;
  const XraySynthesis plan = plan_xray(o);
  const XrayImager imager(o);
  for (int k = 0; k < o.frames; ++k) {
    cv::imwrite((dir.path() / fmt::format("{:03d}.png", k)).string(),
                imager.render(plan.scenes[std::size_t(k)], k));
  }
  VideoTrackingOptions options;
  options.markers = 5;
  options.strict = true;
  VideoReader reader(dir.path());
  const VideoTrackingResult result = track_video(reader, options);
  EXPECT_FALSE(result.missing_report.has_value());
  EXPECT_DOUBLE_EQ(result.detected_fraction, 1.0);
  EXPECT_EQ(result.termination, core::Termination::converged);
  EXPECT_EQ(result.message, "5 markers found in every one of 6 frames");
}

}  // namespace
}  // namespace scincus::tracking
