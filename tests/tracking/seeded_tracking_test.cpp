// Tracking a whole synthetic video through track_video: seeded from first-frame positions (the
// seeds' order kept), a pure-noise frame in the middle of a trial (nothing linked in it, identity
// right after it), and the seeds' bad input. Reference: constructed ground truth (the renderer's
// marker positions).
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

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

struct Trial {
  XraySynthOptions options;
  XraySynthesis plan;
};

// 40 frames, 256 × 224, 6 markers, CNR 6, written as PNGs; frame `noise_frame` (if ≥ 0) is
// rendered without body or markers: grain, vignetting and noise only.
Trial write_trial(const TempDir& dir, int noise_frame = -1) {
  XraySynthOptions o;
  o.frames = 40;
  o.width = 256;
  o.height = 224;
  o.markers = 6;
  o.f_hz = 3.0;
  o.cnr = 6.0;
  o.seed = 5;
  const Trial t{o, plan_xray(o)};
  const XrayImager imager(t.options);
  for (int k = 0; k < t.options.frames; ++k) {
    const XrayScene scene = k == noise_frame ? XrayScene{} : t.plan.scenes[std::size_t(k)];
    cv::imwrite((dir.path() / fmt::format("{:03d}.png", k)).string(), imager.render(scene, k));
  }
  return t;
}

TEST(SeededTracking, FollowsTheTruthKeepingTheSeedsOrder) {
  TempDir dir;
  const Trial t = write_trial(dir);
  VideoTrackingOptions options;
  // Seeds in reverse body order, 1.5 px off the truth: the order must be kept as given, and the
  // seed refined onto the marker in frame 0.
  const int n = t.options.markers;
  for (int i = n - 1; i >= 0; --i) {
    options.seeds_px.emplace_back(t.plan.truth_x_px(0, i) + 1.0, t.plan.truth_y_px(0, i) - 1.1);
  }
  VideoReader reader(dir.path());
  const VideoTrackingResult result = track_video(reader, options);
  ASSERT_EQ(result.tracks.frames(), t.options.frames);
  ASSERT_EQ(result.tracks.markers(), n);
  EXPECT_FALSE(result.snout_known);  // the seeds' order, not the motion's
  double sum2 = 0.0;
  int count = 0;
  for (int k = 0; k < t.options.frames; ++k) {
    for (int j = 0; j < n; ++j) {
      const int truth = n - 1 - j;
      ASSERT_TRUE(std::isfinite(result.tracks.x_px(k, j))) << "frame " << k << " marker " << j;
      const double d = std::hypot(result.tracks.x_px(k, j) - t.plan.truth_x_px(k, truth),
                                  result.tracks.y_px(k, j) - t.plan.truth_y_px(k, truth));
      EXPECT_LT(d, 2.0) << "frame " << k << " marker " << j;  // no swap (markers ≥ 15 px apart)
      sum2 += d * d;
      ++count;
    }
  }
  // Same bound as the unseeded command test (CNR 6, texture and tail bias; see there).
  EXPECT_LT(std::sqrt(sum2 / count), 0.6);
}

TEST(SeededTracking, PureNoiseFrameLinksNothingAndIdentitySurvivesIt) {
  TempDir dir;
  const int noise_frame = 20;
  const Trial t = write_trial(dir, noise_frame);
  VideoTrackingOptions options;
  options.markers = t.options.markers;
  VideoReader reader(dir.path());
  const VideoTrackingResult result = track_video(reader, options);
  ASSERT_EQ(result.tracks.frames(), t.options.frames);
  const int n = t.options.markers;
  for (int j = 0; j < n; ++j) {
    EXPECT_FALSE(std::isfinite(result.tracks.x_px(noise_frame, j))) << "marker " << j;
  }
  EXPECT_EQ(result.identity_breaks, 0);
  // After the gap every track is on its own marker (marker j ↔ truth j: snout-to-tail order).
  for (int k = noise_frame + 1; k < t.options.frames; ++k) {
    for (int j = 0; j < n; ++j) {
      ASSERT_TRUE(std::isfinite(result.tracks.x_px(k, j))) << "frame " << k << " marker " << j;
      EXPECT_LT(std::hypot(result.tracks.x_px(k, j) - t.plan.truth_x_px(k, j),
                           result.tracks.y_px(k, j) - t.plan.truth_y_px(k, j)),
                2.0)
          << "frame " << k << " marker " << j;
    }
  }
}

TEST(AutomaticMarkerCount, CountsTheRenderedMarkersNotTheBodysEnds) {
  // Without --markers the count comes from the first frames; the body's tapering snout and tail
  // tip also pass the detection threshold (≈ 6–8 noise SDs on these frames) and must not count.
  for (const auto& [markers, cnr, width] : {std::tuple{6, 6.0, 256}, std::tuple{10, 5.0, 512}}) {
    TempDir dir;
    XraySynthOptions o;
    o.frames = 12;
    o.width = width;
    o.height = width == 256 ? 224 : 512;
    o.markers = markers;
    o.cnr = cnr;
    const XraySynthesis plan = plan_xray(o);
    const XrayImager imager(o);
    for (int k = 0; k < o.frames; ++k) {
      cv::imwrite((dir.path() / fmt::format("{:03d}.png", k)).string(),
                  imager.render(plan.scenes[std::size_t(k)], k));
    }
    VideoReader reader(dir.path());
    const VideoTrackingResult result = track_video(reader, VideoTrackingOptions{});
    EXPECT_EQ(result.tracks.markers(), markers) << width << " px, CNR " << cnr;
  }
}

TEST(SeededTracking, BadSeedsAreRefused) {
  TempDir dir;
  write_trial(dir);
  VideoTrackingOptions options;
  options.seeds_px = {{40.0, 50.0}, {900.0, 50.0}};  // the second outside the 256 × 224 frame
  {
    VideoReader reader(dir.path());
    EXPECT_THROW(track_video(reader, options), core::InputError);
  }
  options.seeds_px = {{40.0, 50.0}, {60.0, 50.0}};
  options.markers = 3;  // disagrees with the two seeds
  {
    VideoReader reader(dir.path());
    EXPECT_THROW(track_video(reader, options), core::InputError);
  }
  options.markers = 0;
  options.seeds_px = {{40.0, std::nan("")}};
  {
    VideoReader reader(dir.path());
    EXPECT_THROW(track_video(reader, options), core::InputError);
  }
}

}  // namespace
}  // namespace scincus::tracking
