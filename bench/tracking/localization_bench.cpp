// Localization accuracy against the Cramér–Rao lower bound, detection + localization throughput,
// and the accuracy-versus-time table per method and band-pass size (docs/tracking.md, tracking-A).
//
//   bench_tracking_localization [--quick | --tracking]   (--tracking: the reference trial alone)
//
// The bound is computed here for the renderer's own model (tracking/xray_renderer.hpp): a disc of
// radius R blurred by σ and averaged over the pixel (marker_profile), depth c on a flat level L,
// noise variance gain·μ + read² + 1/12 (8-bit rounding), unknowns (x0, y0, L, c). Fisher
// information of a Gaussian with mean μ(θ) and variance v(θ):
//   F_ab = Σ_i ∂_a μ ∂_b μ / v + ½ Σ_i ∂_a v ∂_b v / v².
// The radial bound is sqrt([F⁻¹]_xx + [F⁻¹]_yy), averaged (in quadrature) over sub-pixel positions.
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Dense>
#include <opencv2/core.hpp>

#include "tests/tracking/textured_frames.hpp"
#include "tracking/marker_detection.hpp"
#include "tracking/video_tracking.hpp"
#include "tracking/xray_renderer.hpp"

using namespace scincus::tracking;
using Clock = std::chrono::steady_clock;

namespace {

// The localizers compared: each method, and the model with each spot profile.
struct Variant {
  const char* name;
  LocalizationMethod method;
  MarkerProfile profile;
};
constexpr Variant kVariants[] = {
    {"model, auto profile (default)", LocalizationMethod::model, MarkerProfile::adaptive},
    {"model, gaussian profile", LocalizationMethod::model, MarkerProfile::gaussian},
    {"model, disc profile", LocalizationMethod::model, MarkerProfile::disc},
    {"centroid", LocalizationMethod::centroid, MarkerProfile::gaussian},
    {"gaussian", LocalizationMethod::gaussian, MarkerProfile::gaussian},
};

// marker_profile auto: the edge blur from the detections of the first frames, as the tracker
// fits it (frames apart from those measured).
template <class Render>
void adapt(MarkerDetector& detector, Render&& render) {
  for (int k = 0; k < 10 && detector.needs_profile(); ++k) {
    const cv::Mat frame = render(k);
    const PreparedFrame prepared = detector.prepare(frame);
    detector.adapt_profile(prepared, detector.detect(prepared));
  }
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// CPU time of this thread, s: the shared build machine's load inflates wall-clock times, not this.
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

XraySynthOptions flat_options(double cnr, int size = 192) {
  XraySynthOptions o;
  o.width = o.height = size;
  o.cnr = cnr;
  o.texture_contrast = 0.0;
  o.vignetting = 0.0;
  o.body_contrast = 0.0;  // markers on a flat level: the CNR holds exactly at every marker
  return o;
}

double crlb_radial(const XraySynthOptions& o, const XrayImager& imager, double fx, double fy) {
  const double radius = 0.5 * o.marker_diameter_px, sigma = o.blur_sigma_px;
  const double level = o.background_dn, depth = imager.marker_depth();
  const double gain = imager.gain_dn_per_photon();
  const double read2 = o.read_noise_dn * o.read_noise_dn + 1.0 / 12.0;
  const int reach = int(std::ceil(radius + 5 * sigma + 2));
  const double h = 1e-4;
  Eigen::Matrix4d fisher = Eigen::Matrix4d::Zero();
  for (int y = -reach; y <= reach; ++y) {
    for (int x = -reach; x <= reach; ++x) {
      const double dx = x - fx, dy = y - fy;
      const double d = marker_profile(dx, dy, radius, sigma);
      const double mu = level * (1 - depth * d);
      // ∂μ/∂x0 = −L c ∂D/∂dx · (−1): central differences of the same profile function.
      const double ddx =
          (marker_profile(dx + h, dy, radius, sigma) - marker_profile(dx - h, dy, radius, sigma)) /
          (2 * h);
      const double ddy =
          (marker_profile(dx, dy + h, radius, sigma) - marker_profile(dx, dy - h, radius, sigma)) /
          (2 * h);
      Eigen::Vector4d dmu(level * depth * ddx, level * depth * ddy, 1 - depth * d, -level * d);
      const double v = gain * mu + read2;
      const Eigen::Vector4d dv = gain * dmu;
      fisher += dmu * dmu.transpose() / v + 0.5 * dv * dv.transpose() / (v * v);
    }
  }
  const Eigen::Matrix4d inverse = fisher.inverse();
  return std::sqrt(inverse(0, 0) + inverse(1, 1));
}

// Markers on a grid 40 px apart at random sub-pixel offsets.
XrayScene grid_scene(int size, std::mt19937& rng) {
  std::uniform_real_distribution<double> offset(-0.5, 0.5);
  XrayScene scene;
  for (int y = 24; y + 24 <= size; y += 40) {
    for (int x = 24; x + 24 <= size; x += 40) {
      scene.markers_px.emplace_back(x + offset(rng), y + offset(rng));
    }
  }
  return scene;
}

struct Accuracy {
  double rms = 0, found = 0, false_per_frame = 0, us_per_marker = 0, crlb = 0;
  double edge_blur_px = 0;  // the model's fitted disc blur (0: Gaussian spot)
};

Accuracy measure(double cnr, DetectionOptions options, int frames) {
  const XraySynthOptions o = flat_options(cnr);
  const XrayImager imager(o);
  MarkerDetector detector(options);
  std::mt19937 calibration_rng(5);
  adapt(detector,
        [&](int k) { return imager.render(grid_scene(o.width, calibration_rng), 1000 + k); });
  std::mt19937 rng(17);
  double sum2 = 0, crlb2 = 0, seconds = 0;
  long matched = 0, total = 0, extra = 0, localized = 0;
  for (int k = 0; k < frames; ++k) {
    const XrayScene scene = grid_scene(o.width, rng);
    const cv::Mat frame = imager.render(scene, k);
    const PreparedFrame prepared = detector.prepare(frame);
    const auto detections = detector.detect(prepared);
    // Localization cost alone: from the rounded true centre, as the detector starts from a peak.
    const double start = cpu_seconds();
    for (const auto& t : scene.markers_px) {
      volatile double sink = detector.localize(prepared, std::round(t.x()), std::round(t.y())).x_px;
      (void)sink;
    }
    seconds += cpu_seconds() - start;
    localized += long(scene.markers_px.size());
    int hits = 0;
    for (const auto& t : scene.markers_px) {
      ++total;
      crlb2 +=
          std::pow(crlb_radial(o, imager, t.x() - std::round(t.x()), t.y() - std::round(t.y())), 2);
      double best = 1e9;
      for (const auto& d : detections)
        best = std::min(best, std::hypot(d.x_px - t.x(), d.y_px - t.y()));
      if (best < 0.5 * o.marker_diameter_px) {
        sum2 += best * best;
        ++matched;
        ++hits;
      }
    }
    extra += long(detections.size()) - hits;
  }
  Accuracy a;
  a.rms = std::sqrt(sum2 / double(std::max(1L, matched)));
  a.crlb = std::sqrt(crlb2 / double(total));
  a.found = double(matched) / double(total);
  a.false_per_frame = double(extra) / frames;
  a.us_per_marker = 1e6 * seconds / double(localized);
  a.edge_blur_px = detector.fitted_edge_blur_px();
  return a;
}

void throughput(int frames) {
  XraySynthOptions o;  // the reference trial: 512 × 512, 10 markers, CNR 5
  o.frames = 100;
  const XraySynthesis plan = plan_xray(o);
  const XrayImager imager(o);
  std::vector<cv::Mat> images;
  for (int k = 0; k < o.frames; ++k)
    images.push_back(imager.render(plan.scenes[std::size_t(k)], k));
  fmt::print(
      "\n### Detection + localization throughput (512×512 8-bit, 10 markers, one core, CPU "
      "time)\n\nFull-frame search in every frame (no tracking shortcut); up to 56 candidates "
      "localized per frame, as the tracker asks for.\n\n");
  fmt::print(
      "| method | frames/s | ms/frame | prepare ms | detect+localize ms "
      "|\n|---|---|---|---|---|\n");
  for (const Variant& variant : kVariants) {
    DetectionOptions options;
    options.method = variant.method;
    options.marker_profile = variant.profile;
    MarkerDetector detector(options);
    adapt(detector, [&](int k) { return images[std::size_t(k)]; });
    double prepare_s = 0, detect_s = 0;
    std::size_t found = 0;
    for (int k = 0; k < frames; ++k) {
      const cv::Mat& image = images[std::size_t(k % o.frames)];
      const double t0 = cpu_seconds();
      const PreparedFrame prepared = detector.prepare(image);
      const double t1 = cpu_seconds();
      found += detector.detect(prepared, 56).size();
      const double t2 = cpu_seconds();
      prepare_s += t1 - t0;
      detect_s += t2 - t1;
    }
    const double per = (prepare_s + detect_s) / frames;
    fmt::print("| {} | {:.0f} | {:.3f} | {:.3f} | {:.3f} |\n", variant.name, 1.0 / per, 1e3 * per,
               1e3 * prepare_s / frames, 1e3 * detect_s / frames);
    fmt::print("(candidates localized per frame: {:.1f})\n", double(found) / frames);
  }
}

void reference_trial() {
  XraySynthOptions o;  // 500 frames, 512 × 512, 10 markers, CNR 5, 250 fps (2 s)
  auto start = Clock::now();
  const XraySynthesis plan = plan_xray(o);
  const XrayImager imager(o);
  std::vector<cv::Mat> images;
  for (int k = 0; k < o.frames; ++k)
    images.push_back(imager.render(plan.scenes[std::size_t(k)], k));
  const double render_s = seconds_since(start);
  fmt::print(
      "\n### Reference trial (500 frames, 512×512, 10 markers, CNR 5): identity and accuracy\n\n");
  fmt::print("render (no encoding): {:.2f} s\n\n", render_s);
  fmt::print(
      "Detection + localization + linking during tracking: track_video's CPU time on the frames "
      "in memory less that of reading them alone, per frame; after the first frame each track "
      "searches near its prediction, the full-frame detection only where that fails and every "
      "50th frame.\n\n");
  fmt::print(
      "| method | detected | identity swaps (frames) | breaks | RMS px | track CPU s | reading "
      "CPU s | tracking ms/frame | tracking frames/s "
      "|\n|---|---|---|---|---|---|---|---|---|\n");
  for (const Variant& variant : kVariants) {
    VideoTrackingOptions options;
    options.markers = o.markers;
    options.detection.method = variant.method;
    options.detection.marker_profile = variant.profile;
    // From memory (a FrameStack), so that no decoding enters the times; reading the stack
    // alone (the conversion to float the tracker reads) is timed and taken off.
    static std::vector<unsigned char> stack_data;
    static double read_s = -1;
    FrameStack stack;
    stack.frames = o.frames, stack.height = o.height, stack.width = o.width;
    if (read_s < 0) {
      for (const auto& image : images)
        stack_data.insert(stack_data.end(), image.datastart, image.dataend);
      stack.data = stack_data.data();
      double best = 1e9;
      for (int pass = 0; pass < 3; ++pass) {  // the least of three: the machine is shared
        VideoReader alone(stack);
        cv::Mat frame;
        const double t0 = cpu_seconds();
        while (alone.read(frame)) {
        }
        best = std::min(best, cpu_seconds() - t0);
      }
      read_s = best;
    }
    stack.data = stack_data.data();
    VideoReader reader(stack);
    const double t0 = cpu_seconds();
    const VideoTrackingResult result = track_video(reader, options);
    const double track_s = cpu_seconds() - t0;
    int swaps = 0;
    double sum2 = 0;
    long count = 0;
    for (int k = 0; k < o.frames; ++k) {
      bool swapped = false;
      for (int j = 0; j < o.markers; ++j) {
        const double x = result.tracks.x_px(k, j), y = result.tracks.y_px(k, j);
        if (!std::isfinite(x)) continue;
        int nearest = 0;
        double best = 1e18;
        for (int i = 0; i < o.markers; ++i) {
          const double d = std::hypot(x - plan.truth_x_px(k, i), y - plan.truth_y_px(k, i));
          if (d < best) best = d, nearest = i;
        }
        if (nearest != j) swapped = true;
        const double d = std::hypot(x - plan.truth_x_px(k, j), y - plan.truth_y_px(k, j));
        sum2 += d * d;
        ++count;
      }
      swaps += swapped;
    }
    const double per_frame = (track_s - read_s) / o.frames;
    fmt::print("| {} | {:.4f} | {} | {} | {:.3f} | {:.2f} | {:.2f} | {:.3f} | {:.0f} |\n",
               variant.name, result.detected_fraction, swaps, result.identity_breaks,
               std::sqrt(sum2 / double(std::max(1L, count))), track_s, read_s, 1e3 * per_frame,
               1.0 / per_frame);
  }
}

// Accuracy versus time per method on the second, independent renderer (textured_frames.hpp:
// grain, vignetting, soft shadow, signal-dependent noise, optionally motion blur), with the
// difference-of-Gaussians + 3-iteration centroid reference beside it. Whole detection per frame.
void textured(int frames) {
  fmt::print(
      "\n### Textured frames (second renderer): accuracy versus time, 256², 10 markers of 6 px, "
      "CNR 5, {} frames per case\n\n",
      frames);
  fmt::print("| frames | method | RMS px | missing % | extra / frame | ms / frame |\n");
  fmt::print("|---|---|---|---|---|---|\n");
  struct Case {
    const char* name;
    scincus::testing::TexturedFrameOptions options;
  };
  std::vector<Case> cases(3);
  cases[0].name = "grain 3 px";
  cases[1].name = "grain 3 px + motion blur 3 px";
  cases[1].options.speed_px_per_frame = 3.0;
  cases[2].name = "coarse grain 8 px, 4 %";
  cases[2].options.grain_length_px = 8.0;
  cases[2].options.grain_rms = 0.04;
  for (const auto& c : cases) {
    std::vector<scincus::testing::TexturedFrame> images;
    scincus::testing::TexturedRenderer renderer(c.options, 31);
    for (int k = 0; k < frames; ++k) images.push_back(renderer.render());
    auto report = [&](const std::string& method, auto&& locate) {
      double sum2 = 0, seconds = 0;
      long matched = 0, total = 0, extra = 0;
      for (const auto& frame : images) {
        const double t0 = cpu_seconds();
        const std::vector<cv::Point2d> found = locate(frame.image);
        seconds += cpu_seconds() - t0;
        int hits = 0;
        for (const auto& t : frame.truth_px) {
          ++total;
          double best = 1e9;
          for (const auto& f : found) best = std::min(best, std::hypot(f.x - t.x, f.y - t.y));
          if (best < 3.0) sum2 += best * best, ++matched, ++hits;
        }
        extra += long(found.size()) - hits;
      }
      fmt::print("| {} | {} | {:.3f} | {:.2f} | {:.2f} | {:.3f} |\n", c.name, method,
                 std::sqrt(sum2 / double(std::max(1L, matched))),
                 100.0 * (1.0 - double(matched) / double(total)), double(extra) / frames,
                 1e3 * seconds / frames);
    };
    for (const Variant& variant : kVariants) {
      DetectionOptions options;
      options.method = variant.method;
      options.marker_profile = variant.profile;
      MarkerDetector detector(options);
      adapt(detector, [&](int k) { return images[std::size_t(k)].image; });
      report(variant.name, [&](const cv::Mat& image) {
        std::vector<cv::Point2d> found;
        for (const auto& d : detector.detect(image)) found.emplace_back(d.x_px, d.y_px);
        return found;
      });
    }
    report("reference: DoG + 3-iteration centroid",
           [](const cv::Mat& image) { return scincus::testing::dog_centroid(image, 6.0); });
  }
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  cv::setNumThreads(1);
  if (argc > 1 && std::strcmp(argv[1], "--tracking") == 0) {  // the reference trial alone
    reference_trial();
    return 0;
  }
  const int frames = quick ? 6 : 60;  // 16 markers per 192² frame
  fmt::print("## tracking-A: localization accuracy vs the Cramér–Rao bound\n\n");
  fmt::print(
      "Disc 6 px, blur σ 0.8 px, flat level 160 DN, Poisson (500 photons/px) + read noise 4 DN, "
      "8-bit; {} markers per CNR at random sub-pixel positions.\n\n",
      frames * 16);
  fmt::print(
      "| CNR | method | band-pass σ px | window σ px | RMS px | CRLB px | RMS/CRLB | found | "
      "false/frame | µs/marker |\n");
  fmt::print("|---|---|---|---|---|---|---|---|---|---|\n");
  for (double cnr : {5.0, 2.0}) {
    for (const Variant& variant : kVariants) {
      const LocalizationMethod method = variant.method;
      for (double bandpass : {0.0, 1.0, 1.4, 2.2, 3.0}) {
        DetectionOptions options;
        options.method = method;
        options.marker_profile = variant.profile;
        options.bandpass_sigma_px = bandpass;
        const Accuracy a = measure(cnr, options, frames);
        fmt::print(
            "| {} | {} | {} | {:.2f} | {:.3f} | {:.3f} | {:.2f} | {:.3f} | {:.2f} | {:.2f} |\n",
            cnr,
            a.edge_blur_px > 0 && variant.profile == MarkerProfile::adaptive
                ? fmt::format("{} (fitted edge blur {:.2f} px)", variant.name, a.edge_blur_px)
                : std::string(variant.name),
            bandpass > 0 ? fmt::format("{:.1f}", bandpass)
                         : fmt::format("{:.2f} (default)", options.effective_bandpass_sigma()),
            options.effective_window_sigma(), a.rms, a.crlb, a.rms / a.crlb, a.found,
            a.false_per_frame, a.us_per_marker);
      }
    }
  }
  throughput(quick ? 50 : 1000);
  textured(quick ? 10 : 100);
  if (!quick) reference_trial();
  return 0;
}
