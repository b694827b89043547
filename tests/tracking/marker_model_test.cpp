// The marker model: what is a marker and what is not. Reference: constructed ground truth — frames
// drawn here (not by the project's renderer) with anti-aliased dark discs of the given diameter
// next to things that are not markers: a step edge (a bone border), a dark patch five diameters
// across, the end of a thin dark line (a wire), a bright spot, and a field boundary with black
// outside.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "tracking/field_of_view.hpp"
#include "tracking/marker_detection.hpp"

namespace scincus::tracking {
namespace {

// Fraction of the pixel centred at (x, y) covered by a disc (8 × 8 sub-samples).
double disc_cover(double x, double y, double cx, double cy, double radius) {
  int inside = 0;
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j) {
      const double u = x - 0.5 + (i + 0.5) / 8 - cx, v = y - 0.5 + (j + 0.5) / 8 - cy;
      inside += u * u + v * v <= radius * radius;
    }
  }
  return inside / 64.0;
}

// Level 150 DN; dark discs (depth 30 %), then blur σ 0.7 px and Gaussian noise of SD 3 DN.
struct Scene {
  cv::Mat level;  // CV_32F, before noise
  std::vector<cv::Point2d> markers;
};

void add_disc(Scene& scene, double cx, double cy, double diameter, double depth) {
  const double r = 0.5 * diameter;
  for (int y = int(cy - r - 2); y <= int(cy + r + 2); ++y) {
    for (int x = int(cx - r - 2); x <= int(cx + r + 2); ++x) {
      scene.level.at<float>(y, x) *= float(1.0 - depth * disc_cover(x, y, cx, cy, r));
    }
  }
}

cv::Mat finish(const Scene& scene, unsigned seed) {
  cv::Mat blurred;
  cv::GaussianBlur(scene.level, blurred, cv::Size(), 0.7);
  cv::Mat noise(blurred.size(), CV_32F);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0, 3);
  cv::Mat out;
  cv::Mat(blurred + noise).convertTo(out, CV_8U);
  return out;
}

// Markers (5 px) on a flat field, beside an edge, a big dark patch, a wire and a bright spot.
Scene cluttered_scene() {
  Scene s;
  s.level = cv::Mat(240, 320, CV_32F, cv::Scalar(150));
  // A bone border: the right third 30 % darker, a step blurred by 1 px.
  for (int y = 0; y < 240; ++y) {
    for (int x = 0; x < 320; ++x) {
      s.level.at<float>(y, x) *= float(1.0 - 0.3 * 0.5 * (1 + std::erf((x - 230.3) / 1.4)));
    }
  }
  cv::Mat patch = cv::Mat::zeros(240, 320, CV_32F);
  cv::circle(patch, cv::Point(60, 180), 13, cv::Scalar(1), cv::FILLED, cv::LINE_AA);
  s.level = s.level.mul(1.0 - 0.3 * patch);
  cv::Mat wire = cv::Mat::zeros(240, 320, CV_32F);
  cv::line(wire, cv::Point(150, 240), cv::Point(150, 170), cv::Scalar(1), 2, cv::LINE_AA);
  s.level = s.level.mul(1.0 - 0.6 * wire);
  cv::Mat bright = cv::Mat::zeros(240, 320, CV_32F);
  cv::circle(bright, cv::Point(110, 120), 2, cv::Scalar(1), cv::FILLED, cv::LINE_AA);
  s.level = s.level.mul(1.0 + 0.3 * bright);
  for (const cv::Point2d p :
       {cv::Point2d(40.3, 40.6), cv::Point2d(100.7, 45.2), cv::Point2d(170.1, 60.8),
        cv::Point2d(60.4, 110.5), cv::Point2d(200.6, 130.3), cv::Point2d(270.2, 60.7)}) {
    add_disc(s, p.x, p.y, 5.0, 0.3);
    s.markers.push_back(p);
  }
  return s;
}

double nearest(const std::vector<cv::Point2d>& points, double x, double y) {
  double best = 1e9;
  for (const auto& p : points) best = std::min(best, std::hypot(p.x - x, p.y - y));
  return best;
}

DetectionOptions options_for(double diameter) {
  DetectionOptions o;
  o.marker_diameter_px = diameter;
  return o;
}

TEST(MarkerModel, MarkersScoreHighAndClutterLow) {
  const Scene scene = cluttered_scene();
  const cv::Mat frame = finish(scene, 1);
  const MarkerDetector detector(options_for(5.0));
  const PreparedFrame prepared = detector.prepare(frame);
  for (const auto& m : scene.markers) {
    const MarkerScore s = detector.score(prepared, m.x, m.y);
    EXPECT_GT(s.likeness, 0.8) << m.x << ", " << m.y;
    EXPECT_GT(s.significance, 20.0) << m.x << ", " << m.y;
    // The derivative terms recover the offset from the rounded position to a tenth of a pixel.
    const MarkerScore r = detector.score(prepared, std::round(m.x), std::round(m.y));
    EXPECT_NEAR(std::round(m.x) + r.shift_x_px, m.x, 0.15);
    EXPECT_NEAR(std::round(m.y) + r.shift_y_px, m.y, 0.15);
  }
  // Not markers: along the edge, the patch's centre and rim, the wire's end, the bright spot.
  for (const cv::Point2d p : {cv::Point2d(231, 120), cv::Point2d(232, 200), cv::Point2d(60, 180),
                              cv::Point2d(60, 168), cv::Point2d(150, 171), cv::Point2d(110, 120)}) {
    EXPECT_LT(detector.score(prepared, p.x, p.y).likeness, 0.5) << p.x << ", " << p.y;
  }
  EXPECT_EQ(detector.score(prepared, 110, 120).likeness, 0.0);  // bright: no dark spot at all
}

TEST(MarkerModel, DetectFindsOnlyTheMarkersAndQualityMeansMarkerLike) {
  const Scene scene = cluttered_scene();
  const MarkerDetector detector(options_for(5.0));
  for (unsigned seed : {1u, 2u, 3u}) {
    const auto detections = detector.detect(finish(scene, seed));
    ASSERT_EQ(detections.size(), scene.markers.size()) << "seed " << seed;
    for (const auto& d : detections) {
      EXPECT_LT(nearest(scene.markers, d.x_px, d.y_px), 0.3) << d.x_px << ", " << d.y_px;
      EXPECT_GT(d.quality, 0.7f);
      EXPECT_LE(d.quality, 1.0f);
    }
  }
  // Asked for more than there are: still only the markers, never the clutter.
  EXPECT_EQ(detector.detect(finish(scene, 4), 20).size(), scene.markers.size());
}

TEST(MarkerModel, LowContrastMarkersStayMarkerLike) {
  // Depth 6 % on 150 DN with 3 DN noise: contrast-to-noise 3 per pixel. The noise allowance
  // (two SDs of the residual's χ²) keeps a pure-noise residual from counting as structure.
  Scene s;
  s.level = cv::Mat(120, 120, CV_32F, cv::Scalar(150));
  for (const cv::Point2d p : {cv::Point2d(30.2, 30.7), cv::Point2d(90.6, 30.1),
                              cv::Point2d(30.5, 90.4), cv::Point2d(90.3, 90.9)}) {
    add_disc(s, p.x, p.y, 6.0, 0.06);
    s.markers.push_back(p);
  }
  const MarkerDetector detector(options_for(6.0));
  int found = 0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    for (const auto& d : detector.detect(finish(s, seed))) {
      found += nearest(s.markers, d.x_px, d.y_px) < 1.0;
    }
  }
  EXPECT_GE(found, 18);  // of 20
}

TEST(MarkerModel, FieldBoundaryIsNotAMarker) {
  // A bright disc field on black, markers inside; the black surround is the darkest thing in the
  // frame, and without the field mask its edge is the strongest band-pass response.
  Scene s;
  s.level = cv::Mat::zeros(300, 300, CV_32F);
  cv::circle(s.level, cv::Point(150, 150), 140, cv::Scalar(150), cv::FILLED, cv::LINE_AA);
  for (const cv::Point2d p : {cv::Point2d(150.3, 150.6), cv::Point2d(100.7, 90.2),
                              cv::Point2d(210.1, 200.8), cv::Point2d(60.4, 160.5)}) {
    add_disc(s, p.x, p.y, 4.0, 0.35);
    s.markers.push_back(p);
  }
  const cv::Mat frame = finish(s, 9);
  const FieldOfView field = find_field_of_view(frame, 4.0);
  ASSERT_EQ(field.kind, FieldKind::ellipse);
  const MarkerDetector detector(options_for(4.0));
  const auto detections = detector.detect(detector.prepare(frame, field.usable), 10);
  ASSERT_EQ(detections.size(), s.markers.size());
  for (const auto& d : detections) {
    EXPECT_LT(nearest(s.markers, d.x_px, d.y_px), 0.3);
    EXPECT_TRUE(field.contains(d.x_px, d.y_px));
  }
}

// The two spot profiles of the model method on spots drawn here at random sub-pixel positions
// (5 × 8 grid, 4 frames): sharp discs (blur 0.7 px, not the detector's assumed 0.8) and Gaussian
// blobs of the same second moment. Each profile is best on the shape it describes; the numbers
// are printed so that the trade-off docs/tracking.md reports can be read off.
double rms_error(MarkerProfile profile, bool gaussian_blobs) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> offset(-0.5, 0.5);
  DetectionOptions o = options_for(6.0);
  o.marker_profile = profile;
  MarkerDetector detector(o);
  double sum2 = 0;
  int count = 0;
  for (int frame = 0; frame < 4; ++frame) {
    Scene s;
    s.level = cv::Mat(200, 320, CV_32F, cv::Scalar(150));
    for (int i = 0; i < 8; ++i) {
      for (int j = 0; j < 5; ++j) {
        const cv::Point2d p(30 + 37.0 * i + offset(rng), 30 + 36.0 * j + offset(rng));
        if (gaussian_blobs) {
          const double sd = std::sqrt(9.0 / 4 + 0.49);  // the disc's per-axis variance + blur
          for (int y = int(p.y) - 10; y <= int(p.y) + 10; ++y) {
            for (int x = int(p.x) - 10; x <= int(p.x) + 10; ++x) {
              const double r2 = (x - p.x) * (x - p.x) + (y - p.y) * (y - p.y);
              s.level.at<float>(y, x) *= float(1.0 - 0.3 * std::exp(-r2 / (2 * sd * sd)));
            }
          }
        } else {
          add_disc(s, p.x, p.y, 6.0, 0.3);
        }
        s.markers.push_back(p);
      }
    }
    const cv::Mat image = finish(s, 100 + unsigned(frame));
    const PreparedFrame prepared = detector.prepare(image);
    // auto: the edge blur fitted to the first frame, which is then localized again with it.
    if (detector.needs_profile()) detector.adapt_profile(prepared, detector.detect(prepared));
    for (const auto& d : detector.detect(prepared)) {
      const double e = nearest(s.markers, d.x_px, d.y_px);
      if (e < 2.0) sum2 += e * e, ++count;
    }
    EXPECT_GE(count, 40 * (frame + 1) - 1);
  }
  return std::sqrt(sum2 / std::max(1, count));
}

TEST(MarkerModel, EachSpotProfileIsBestOnTheShapeItDescribes) {
  const double disc_on_discs = rms_error(MarkerProfile::disc, false);
  const double gauss_on_discs = rms_error(MarkerProfile::gaussian, false);
  const double disc_on_blobs = rms_error(MarkerProfile::disc, true);
  const double gauss_on_blobs = rms_error(MarkerProfile::gaussian, true);
  std::printf("sharp discs: disc profile %.3f px, gaussian profile %.3f px\n", disc_on_discs,
              gauss_on_discs);
  std::printf("gaussian blobs: disc profile %.3f px, gaussian profile %.3f px\n", disc_on_blobs,
              gauss_on_blobs);
  EXPECT_LT(disc_on_discs, 0.95 * gauss_on_discs);
  EXPECT_LT(gauss_on_blobs, disc_on_blobs);
}

// The adaptive spot (the default, auto) picks the right shape from the data: on sharp discs it
// fits a disc and is within a few % of the disc profile; on Gaussian blobs it falls back to the
// Gaussian spot and matches it. The fitted blur of the sharp discs is the drawn 0.7 px plus the
// pixel's own width (1/12 px² of variance) and 8-bit rounding, so near 0.75 px.
TEST(MarkerModel, AdaptiveSpotIsAsGoodAsTheBestFixedProfileOnEachShape) {
  const double auto_on_discs = rms_error(MarkerProfile::adaptive, false);
  const double disc_on_discs = rms_error(MarkerProfile::disc, false);
  const double auto_on_blobs = rms_error(MarkerProfile::adaptive, true);
  const double gauss_on_blobs = rms_error(MarkerProfile::gaussian, true);
  std::printf(
      "sharp discs: auto %.3f px, disc %.3f px; gaussian blobs: auto %.3f px, gaussian "
      "%.3f px\n",
      auto_on_discs, disc_on_discs, auto_on_blobs, gauss_on_blobs);
  EXPECT_LT(auto_on_discs, 1.03 * disc_on_discs);
  EXPECT_LT(auto_on_blobs, 1.03 * gauss_on_blobs);
}

TEST(MarkerModel, AdaptiveSpotFitsTheEdgeBlurOfSharpDiscs) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> offset(-0.5, 0.5);
  MarkerDetector detector(options_for(6.0));
  ASSERT_TRUE(detector.needs_profile());
  Scene s;
  s.level = cv::Mat(200, 320, CV_32F, cv::Scalar(150));
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 5; ++j)
      add_disc(s, 30 + 37.0 * i + offset(rng), 30 + 36.0 * j + offset(rng), 6.0, 0.3);
  }
  const PreparedFrame prepared = detector.prepare(finish(s, 7));
  EXPECT_TRUE(detector.adapt_profile(prepared, detector.detect(prepared)));
  EXPECT_FALSE(detector.needs_profile());
  EXPECT_NEAR(detector.edge_blur_px(), std::sqrt(0.49 + 1.0 / 12), 0.15);
}

TEST(MarkerModel, MarkerProfileNamesParseAndPrint) {
  for (const MarkerProfile p :
       {MarkerProfile::adaptive, MarkerProfile::gaussian, MarkerProfile::disc}) {
    MarkerProfile back = MarkerProfile::gaussian;
    EXPECT_TRUE(parse(to_string(p), back));
    EXPECT_EQ(back, p);
  }
  EXPECT_EQ(to_string(DetectionOptions{}.marker_profile), "auto");
  MarkerProfile unchanged = MarkerProfile::disc;
  EXPECT_FALSE(parse("adaptive", unchanged));
  EXPECT_EQ(unchanged, MarkerProfile::disc);
}

TEST(MarkerModel, BadOptionsAreRefused) {
  DetectionOptions o;
  o.min_likeness = 1.5;
  EXPECT_THROW(validate(o), core::InputError);
  o = DetectionOptions{};
  o.min_significance = -1;
  EXPECT_THROW(validate(o), core::InputError);
  const MarkerDetector detector(DetectionOptions{});
  EXPECT_THROW(detector.prepare(cv::Mat(50, 50, CV_8U, cv::Scalar(100)),
                                cv::Mat(40, 40, CV_8U, cv::Scalar(255))),
               core::InputError);
}

}  // namespace
}  // namespace scincus::tracking
