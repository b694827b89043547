#include "tracking/accuracy_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "tracking/marker_detection.hpp"
#include "tracking/wave_fit.hpp"
#include "tracking/xray_renderer.hpp"

namespace scincus::tracking {
namespace {

// Markers on a grid 40 px apart at random sub-pixel offsets, on a flat level (no body, texture or
// vignetting), so the contrast-to-noise ratio holds exactly at every marker.
XrayScene grid_scene(int size, std::mt19937& rng) {
  std::uniform_real_distribution<double> offset(-0.5, 0.5);
  XrayScene scene;
  for (int y = 24; y + 24 <= size; y += 40) {
    for (int x = 24; x + 24 <= size; x += 40)
      scene.markers_px.emplace_back(x + offset(rng), y + offset(rng));
  }
  return scene;
}

struct Localization {
  double rms_px = 0.0, us_per_marker = 0.0;
};

// The grid frames of one sweep: flat (no texture, vignetting or body) or textured (grain texture
// of 3 px correlation at 4 % rms and 25 % vignetting, the project renderer's structure).
XraySynthOptions grid_frames(bool textured) {
  XraySynthOptions synth;
  synth.width = synth.height = 192;
  synth.cnr = 5.0;
  synth.body_contrast = 0.0;
  synth.texture_contrast = textured ? 0.04 : 0.0;
  synth.texture_scale_px = 3.0;
  synth.vignetting = textured ? 0.25 : 0.0;
  return synth;
}

using Locator = std::function<std::vector<cv::Point2d>(const cv::Mat&)>;

// RMS distance from each drawn centre to the nearest position found (within half a diameter),
// and the locator's CPU time per drawn marker.
Localization localize_grid(const Locator& locate, const XraySynthOptions& synth, int frames) {
  const XrayImager imager(synth);
  std::mt19937 rng(17);
  double sum2 = 0.0, seconds = 0.0;
  long matched = 0, markers = 0;
  for (int k = 0; k < frames; ++k) {
    const XrayScene scene = grid_scene(synth.width, rng);
    const cv::Mat frame = imager.render(scene, k);
    const double start = core::thread_cpu_seconds();
    const auto found = locate(frame);
    seconds += core::thread_cpu_seconds() - start;
    markers += long(scene.markers_px.size());
    for (const auto& truth : scene.markers_px) {
      double best = 1e300;
      for (const auto& d : found)
        best = std::min(best, std::hypot(d.x - truth.x(), d.y - truth.y()));
      if (best < 0.5 * synth.marker_diameter_px) {
        sum2 += best * best;
        ++matched;
      }
    }
  }
  return {std::sqrt(sum2 / double(std::max(1L, matched))), 1e6 * seconds / double(markers)};
}

// The detector as the tracker runs it. marker_profile auto: the edge blur is fitted on the first
// frame's detections first (once per video in the tracker, ≈ 40 ms, left out of the cost).
Locator detector_locator(const DetectionOptions& options, const XraySynthOptions& synth) {
  auto detector = std::make_shared<MarkerDetector>(options);
  if (detector->needs_profile()) {
    std::mt19937 rng(5);
    const cv::Mat first = XrayImager(synth).render(grid_scene(synth.width, rng), 1000);
    const PreparedFrame prepared = detector->prepare(first);
    detector->adapt_profile(prepared, detector->detect(prepared));
  }
  return [detector](const cv::Mat& frame) {
    std::vector<cv::Point2d> points;
    for (const auto& d : detector->detect(frame)) points.emplace_back(d.x_px, d.y_px);
    return points;
  };
}

// A plain reference method, independent of MarkerDetector: a difference of Gaussians (σ 1 and
// 3 px) of the inverted frame, its 3 × 3 maxima above 4 robust SDs, each refined by three
// iterations of the DoG-weighted centroid over a disc of one marker diameter.
Locator dog_centroid_locator(double diameter_px) {
  return [diameter_px](const cv::Mat& frame) {
    cv::Mat f, fine, coarse;
    frame.convertTo(f, CV_32F, -1.0);  // markers are dark
    cv::GaussianBlur(f, fine, cv::Size(), 1.0);
    cv::GaussianBlur(f, coarse, cv::Size(), 3.0);
    const cv::Mat dog = fine - coarse;
    cv::Mat sorted = dog.reshape(1, 1).clone();
    cv::sort(sorted, sorted, cv::SORT_ASCENDING);
    const float median = sorted.at<float>(int(sorted.total() / 2));
    cv::Mat deviation = cv::Mat(cv::abs(dog - median)).reshape(1, 1).clone();
    cv::sort(deviation, deviation, cv::SORT_ASCENDING);
    const float threshold =
        median + 4.0f * 1.4826f * deviation.at<float>(int(deviation.total() / 2));
    cv::Mat dilated;
    cv::dilate(dog, dilated, cv::Mat());
    const int r = int(std::ceil(0.5 * diameter_px));
    std::vector<cv::Point2d> points;
    for (int y = r; y < dog.rows - r; ++y) {
      for (int x = r; x < dog.cols - r; ++x) {
        const float v = dog.at<float>(y, x);
        if (v < threshold || v < dilated.at<float>(y, x)) continue;
        double cx = x, cy = y;
        for (int it = 0; it < 3; ++it) {
          double sw = 0.0, sx = 0.0, sy = 0.0;
          for (int j = -r; j <= r; ++j) {
            for (int i = -r; i <= r; ++i) {
              const int px = int(std::lround(cx)) + i, py = int(std::lround(cy)) + j;
              if (px < 0 || py < 0 || px >= dog.cols || py >= dog.rows) continue;
              if (std::hypot(px - cx, py - cy) > 0.5 * diameter_px) continue;
              const double w = std::max(0.0f, dog.at<float>(py, px) - median);
              sw += w;
              sx += w * px;
              sy += w * py;
            }
          }
          if (sw > 0.0) {
            cx = sx / sw;
            cy = sy / sw;
          }
        }
        points.emplace_back(cx, cy);
      }
    }
    return points;
  };
}

core::AccuracySweep localization_sweep(bool quick, bool textured) {
  core::AccuracySweep sweep;
  sweep.module = "tracking";
  const XraySynthOptions synth = grid_frames(textured);
  sweep.title = textured ? "marker localization on textured frames (grain 3 px at 4 %, 25 % "
                           "vignetting, CNR 5, 6 px markers, 192 × 192)"
                         : "marker localization (6 px markers, blur σ 0.8 px, CNR 5, 192 × 192 "
                           "frames)";
  sweep.error_label = "RMS position error (px)";
  sweep.cost_label = "CPU µs per marker (whole detection)";
  sweep.reference =
      "the sub-pixel marker centres the synthetic renderer drew (tracking/xray_renderer.hpp)";
  sweep.details = "tracking.md";
  const DetectionOptions defaults;
  const int frames = quick ? 3 : 20;
  auto add = [&](const Locator& locate, const std::string& setting, bool is_default) {
    const Localization result = localize_grid(locate, synth, frames);
    core::AccuracyPoint point;
    point.setting = setting;
    point.error = result.rms_px;
    point.cost = result.us_per_marker;
    point.is_default = is_default;
    sweep.points.push_back(point);
  };
  for (const LocalizationMethod method :
       {LocalizationMethod::model, LocalizationMethod::centroid, LocalizationMethod::gaussian}) {
    for (const double bandpass : {1.0, 0.0, 3.0}) {  // 0: the default, matched to the marker
      if (textured && bandpass != 0.0) continue;
      DetectionOptions options;
      options.method = method;
      options.bandpass_sigma_px = bandpass;
      std::string setting = fmt::format("{}, band-pass σ {:.1f} px", to_string(method),
                                        options.effective_bandpass_sigma());
      if (method == LocalizationMethod::model) {
        setting += fmt::format(", {} spot", to_string(options.marker_profile));
      }
      add(detector_locator(options, synth), setting,
          method == defaults.method && bandpass == defaults.bandpass_sigma_px);
    }
  }
  // The model's other spot profiles at the default band-pass.
  for (const MarkerProfile profile : {MarkerProfile::gaussian, MarkerProfile::disc}) {
    DetectionOptions options;
    options.marker_profile = profile;
    add(detector_locator(options, synth),
        fmt::format("model, band-pass σ {:.1f} px, {} spot", options.effective_bandpass_sigma(),
                    to_string(profile)),
        false);
  }
  add(dog_centroid_locator(synth.marker_diameter_px),
      "reference: difference of Gaussians + 3-iteration weighted centroid", false);
  return sweep;
}

}  // namespace

core::AccuracySweep localization_accuracy_sweep(bool quick) {
  return localization_sweep(quick, false);
}

core::AccuracySweep textured_localization_accuracy_sweep(bool quick) {
  return localization_sweep(quick, true);
}

core::AccuracySweep wave_fit_accuracy_sweep(bool quick) {
  XraySynthOptions synth;  // 10 markers, 2 s at 250 fps: the tracking issue's reference trial
  const XraySynthesis plan = plan_xray(synth);
  const double noise_m = 5e-5;  // 0.05 mm per coordinate
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, noise_m);
  core::MarkerTracks tracks;
  const int frames = int(plan.truth_x_m.rows()), markers = int(plan.truth_x_m.cols());
  tracks.resize(frames, markers);
  tracks.fps = synth.fps;
  tracks.method = "synthetic";
  for (int f = 0; f < frames; ++f) {
    for (int m = 0; m < markers; ++m) {
      tracks.x_m(f, m) = plan.truth_x_m(f, m) + noise(rng);
      tracks.y_m(f, m) = plan.truth_y_m(f, m) + noise(rng);
      tracks.quality(f, m) = 1.0f;
    }
  }
  core::AccuracySweep sweep;
  sweep.module = "tracking";
  sweep.title = fmt::format("wave fit ({} markers × {} frames, noise 0.05 mm)", markers, frames);
  sweep.error_label = "worst relative error of A, λ, f";
  sweep.cost_label = "CPU ms per fit (FFT guesses and standard errors included)";
  sweep.reference = "the body wave the synthetic trial was built from (core/body_wave.hpp)";
  sweep.details = "tracking.md";
  const WaveFitOptions defaults;
  const std::vector<double> tolerances =
      quick ? std::vector<double>{1e-2, 1e-6, 1e-10}
            : std::vector<double>{1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12};
  for (const double tolerance : tolerances) {
    WaveFitOptions options;
    options.function_tolerance = tolerance;
    options.parameter_tolerance = tolerance * 1e-2;
    const int repeats = quick ? 2 : 10;
    WaveFit fit;
    const double start = core::thread_cpu_seconds();
    for (int i = 0; i < repeats; ++i) fit = fit_wave(tracks, options, "accuracy sweep");
    const double seconds = (core::thread_cpu_seconds() - start) / repeats;
    const auto relative = [](double value, double truth) { return std::abs(value / truth - 1.0); };
    core::AccuracyPoint point;
    point.setting = fmt::format("tolerance {:.0e}", tolerance);
    point.error = std::max({relative(fit.wave.amplitude_m.value, plan.wave.amplitude_m()),
                            relative(fit.wave.lambda_m.value, plan.wave.lambda_m()),
                            relative(fit.wave.f_hz.value, synth.f_hz)});
    point.cost = 1e3 * seconds;
    point.is_default = tolerance == defaults.function_tolerance;
    sweep.points.push_back(point);
  }
  return sweep;
}

}  // namespace scincus::tracking
