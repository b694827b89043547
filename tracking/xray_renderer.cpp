#include "tracking/xray_renderer.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/atomic_directory.hpp"
#include "core/atomic_output.hpp"
#include "core/error.hpp"
#include "core/memory_budget.hpp"
#include "core/settings.hpp"
#include "core/trial_file.hpp"

namespace scincus::tracking {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void bad_option(const std::string& flag, double value, const std::string& rule) {
  throw core::InputError("", flag, core::format_value(value), rule);
}

// Fraction of the body's full width at arc position u = s / L: a rounded snout, a tail that tapers
// from mid-body to a fifth of the width at the tip.
double width_profile(double u) {
  const double head = std::sqrt(std::clamp(u / 0.06, 0.0, 1.0));
  const double tail = u < 0.45 ? 1.0 : 1.0 - 0.8 * (u - 0.45) / 0.55;
  return std::max(0.05, head * tail);
}

Eigen::Vector2d distort(const Eigen::Vector2d& p, const Eigen::Vector2d& centre, double corner2,
                        double k) {
  if (k == 0.0) return p;
  const Eigen::Vector2d d = p - centre;
  return centre + d * (1.0 - k * d.squaredNorm() / corner2);
}

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t index) {
  // splitmix64: decorrelates consecutive seeds and frame indices.
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + index + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

void validate(const XraySynthOptions& o) {
  if (o.frames < 1) bad_option("--frames", o.frames, "at least 1");
  if (!(o.fps > 0)) bad_option("--fps", o.fps, "a positive frame rate");
  if (o.width < 32 || o.height < 32 || o.width > 8192 || o.height > 8192) {
    throw core::InputError("", "--size", fmt::format("{}x{}", o.width, o.height),
                           "WxH between 32x32 and 8192x8192");
  }
  if (o.markers < 1 || o.markers > 200) bad_option("--markers", o.markers, "between 1 and 200");
  if (!(o.marker_diameter_px >= 1.5 && o.marker_diameter_px <= 64)) {
    bad_option("--marker-diameter-px", o.marker_diameter_px, "between 1.5 and 64");
  }
  if (!(o.a_over_lambda >= 0 && o.a_over_lambda <= 0.5)) {
    bad_option("--a-over-lambda", o.a_over_lambda, "between 0 and 0.5");
  }
  if (!(o.xi > 0 && o.xi <= 5)) bad_option("--xi", o.xi, "between 0 (excluded) and 5");
  if (!(o.f_hz > 0 && o.f_hz < o.fps / 2)) {
    bad_option("--frequency", o.f_hz, "positive and below the Nyquist limit fps/2");
  }
  if (!(o.eta >= 0 && o.eta <= 1.5)) bad_option("--eta", o.eta, "between 0 and 1.5");
  if (!(o.cnr > 0)) bad_option("--cnr", o.cnr, "a positive contrast-to-noise ratio");
  if (!(o.distortion >= 0 && o.distortion <= 0.3)) {
    bad_option("--distortion", o.distortion, "between 0 and 0.3");
  }
  if (!(o.body_length_mm > 0)) bad_option("--body-length-mm", o.body_length_mm, "positive");
  if (!(o.px_per_mm >= 0)) bad_option("--px-per-mm", o.px_per_mm, "0 (automatic) or positive");
  if (!(o.first_marker_s >= 0 && o.last_marker_s <= 1 && o.first_marker_s <= o.last_marker_s)) {
    bad_option("first_marker_s", o.first_marker_s, "0 <= first_marker_s <= last_marker_s <= 1");
  }
  if (!(o.blur_sigma_px > 0.05)) bad_option("blur_sigma_px", o.blur_sigma_px, "above 0.05");
  if (!(o.background_dn > 10 && o.background_dn < 250)) {
    bad_option("background_dn", o.background_dn, "between 10 and 250");
  }
  if (!(o.photons_per_pixel > 0)) bad_option("photons_per_pixel", o.photons_per_pixel, "positive");
  if (!(o.read_noise_dn >= 0)) bad_option("read_noise_dn", o.read_noise_dn, "non-negative");
  if (!(o.body_contrast >= 0 && o.body_contrast < 0.9)) {
    bad_option("body_contrast", o.body_contrast, "between 0 and 0.9");
  }
  if (!(o.texture_contrast >= 0 && o.texture_contrast < 0.5)) {
    bad_option("texture_contrast", o.texture_contrast, "between 0 and 0.5");
  }
  if (!(o.vignetting >= 0 && o.vignetting < 0.9)) {
    bad_option("vignetting", o.vignetting, "between 0 and 0.9");
  }
  require_memory(o);
}

void require_memory(const XraySynthOptions& o) {
  // Frames are rendered and written one at a time; what is held whole is per frame (the scene:
  // up to 401 midline points with their widths, the markers) and per marker and frame (the truth
  // matrices and truth.json's positions), plus a few float images of one frame.
  const double frames = o.frames, markers = o.markers;
  const double pixels = double(o.width) * double(o.height);
  core::MemoryEstimate estimate;
  estimate.add("frame scenes", frames, 401 * 24.0 + markers * 16.0 + 128.0);
  estimate.add("marker truth", frames * markers, 6 * 8.0 + 160.0);
  estimate.add("image buffers", pixels, 32.0);
  const bool image_dominates = pixels * 32.0 >= 0.5 * estimate.total_bytes();
  if (image_dominates) {
    estimate.require_fits("", "--size", fmt::format("{}x{}", o.width, o.height));
  } else {
    estimate.require_fits("", "--frames", std::to_string(o.frames));
  }
}

double marker_profile(double dx, double dy, double radius_px, double blur_sigma_px) {
  constexpr int kSub = 4;
  const double inv = 1.0 / (blur_sigma_px * std::sqrt(2.0));
  double sum = 0.0;
  for (int i = 0; i < kSub; ++i) {
    const double sx = dx + (i + 0.5) / kSub - 0.5;
    for (int j = 0; j < kSub; ++j) {
      const double sy = dy + (j + 0.5) / kSub - 0.5;
      const double d = std::sqrt(sx * sx + sy * sy);
      sum += 0.5 * std::erfc((d - radius_px) * inv);
    }
  }
  return sum / (kSub * kSub);
}

XrayImager::XrayImager(const XraySynthOptions& options) : options_(options) {
  const int w = options.width, h = options.height;
  gain_ = options.background_dn / options.photons_per_pixel;
  const double level = options.background_dn * (1.0 - options.body_contrast);
  marker_depth_ = options.cnr * noise_sd_dn(level) / level;
  if (marker_depth_ >= 0.95) {
    bad_option("--cnr", options.cnr,
               fmt::format("at most {:.1f} for this noise level (markers cannot absorb more than "
                           "all the flux)",
                           0.95 * options.cnr / marker_depth_));
  }
  cv::Mat texture(h, w, CV_32F, cv::Scalar(0));
  if (options.texture_contrast > 0) {
    cv::RNG rng(mix_seed(std::uint64_t(options.seed), 0xC0FFEE));
    rng.fill(texture, cv::RNG::NORMAL, 0.0, 1.0);
    cv::GaussianBlur(texture, texture, cv::Size(), options.texture_scale_px);
    cv::Scalar mean, sd;
    cv::meanStdDev(texture, mean, sd);
    texture = (texture - mean[0]) * (options.texture_contrast / std::max(sd[0], 1e-12));
  }
  flat_.create(h, w, CV_32F);
  const double cx = 0.5 * (w - 1), cy = 0.5 * (h - 1);
  const double corner2 = cx * cx + cy * cy;
  for (int y = 0; y < h; ++y) {
    auto* row = flat_.ptr<float>(y);
    const auto* t = texture.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / corner2;
      row[x] = float(options.background_dn * (1.0 - options.vignetting * r2) * (1.0 + t[x]));
    }
  }
}

double XrayImager::noise_sd_dn(double level_dn) const {
  return std::sqrt(gain_ * std::max(level_dn, 0.0) +
                   options_.read_noise_dn * options_.read_noise_dn);
}

cv::Mat XrayImager::expected(const XrayScene& scene) const {
  const int w = options_.width, h = options_.height;
  cv::Mat image = flat_.clone();
  // Body: a tapered band drawn in its bounding box, edges softened by ~1.5 px of tissue blur.
  if (options_.body_contrast > 0 && scene.midline_px.size() >= 2) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (std::size_t i = 0; i < scene.midline_px.size(); ++i) {
      const double r = scene.body_half_width_px[i] + 6;
      x0 = std::min(x0, scene.midline_px[i].x() - r);
      x1 = std::max(x1, scene.midline_px[i].x() + r);
      y0 = std::min(y0, scene.midline_px[i].y() - r);
      y1 = std::max(y1, scene.midline_px[i].y() + r);
    }
    const cv::Rect box = cv::Rect(cv::Point(int(std::floor(x0)), int(std::floor(y0))),
                                  cv::Point(int(std::ceil(x1)) + 1, int(std::ceil(y1)) + 1)) &
                         cv::Rect(0, 0, w, h);
    if (box.area() > 0) {
      cv::Mat mask(box.size(), CV_8U, cv::Scalar(0));
      constexpr int kShift = 3;  // sub-pixel line ends
      auto pt = [&](const Eigen::Vector2d& p) {
        return cv::Point(int(std::lround((p.x() - box.x) * (1 << kShift))),
                         int(std::lround((p.y() - box.y) * (1 << kShift))));
      };
      for (std::size_t i = 0; i + 1 < scene.midline_px.size(); ++i) {
        const double half = 0.5 * (scene.body_half_width_px[i] + scene.body_half_width_px[i + 1]);
        cv::line(mask, pt(scene.midline_px[i]), pt(scene.midline_px[i + 1]), cv::Scalar(255),
                 std::max(1, int(std::lround(2 * half))), cv::LINE_AA, kShift);
      }
      cv::Mat soft;
      mask.convertTo(soft, CV_32F, options_.body_contrast / 255.0);
      cv::GaussianBlur(soft, soft, cv::Size(), 1.5);
      cv::Mat roi = image(box);
      cv::multiply(roi, 1.0 - soft, roi);
    }
  }
  // Markers: overlapping discs absorb no more than one full disc.
  const double radius = 0.5 * options_.marker_diameter_px;
  const int reach = int(std::ceil(radius + 4 * options_.blur_sigma_px + 1));
  cv::Mat markers(h, w, CV_32F, cv::Scalar(0));
  for (const auto& centre : scene.markers_px) {
    const int cx = int(std::lround(centre.x())), cy = int(std::lround(centre.y()));
    for (int y = std::max(0, cy - reach); y <= std::min(h - 1, cy + reach); ++y) {
      auto* row = markers.ptr<float>(y);
      for (int x = std::max(0, cx - reach); x <= std::min(w - 1, cx + reach); ++x) {
        const double v =
            marker_profile(x - centre.x(), y - centre.y(), radius, options_.blur_sigma_px);
        row[x] = float(std::min(1.0, row[x] + v));
      }
    }
  }
  cv::Mat transmission = 1.0 - marker_depth_ * markers;
  cv::multiply(image, transmission, image);
  return image;
}

cv::Mat XrayImager::render(const XrayScene& scene, int index, bool noise) const {
  const cv::Mat mu = expected(scene);
  cv::Mat out(mu.size(), CV_8U);
  cv::Mat gauss;
  if (noise) {
    gauss.create(mu.size(), CV_32F);
    cv::RNG rng(mix_seed(std::uint64_t(options_.seed), std::uint64_t(index) + 1));
    rng.fill(gauss, cv::RNG::NORMAL, 0.0, 1.0);
  }
  const float read2 = float(options_.read_noise_dn * options_.read_noise_dn);
  const float gain = float(gain_);
  for (int y = 0; y < mu.rows; ++y) {
    const auto* m = mu.ptr<float>(y);
    const float* n = noise ? gauss.ptr<float>(y) : nullptr;
    auto* o = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < mu.cols; ++x) {
      float v = m[x];
      if (n) v += std::sqrt(gain * std::max(v, 0.0f) + read2) * n[x];
      o[x] = cv::saturate_cast<std::uint8_t>(v);  // rounds to nearest
    }
  }
  return out;
}

XraySynthesis plan_xray(const XraySynthOptions& o) {
  validate(o);
  const double length_m = o.body_length_mm * 1e-3;
  XraySynthesis plan(core::BodyWave(length_m, o.a_over_lambda, o.xi, o.f_hz));
  const core::BodyWave& wave = plan.wave;
  plan.v_x_m_s = o.eta * wave.wave_speed_m_s();
  for (int j = 0; j < o.markers; ++j) {
    const double u = o.markers == 1 ? o.first_marker_s
                                    : o.first_marker_s + (o.last_marker_s - o.first_marker_s) * j /
                                                             double(o.markers - 1);
    plan.marker_s_m.push_back(u * length_m);
  }
  auto time_of = [&](int frame) { return o.phase_s + frame / o.fps; };
  auto lab = [&](double s, int frame) {
    const double t = time_of(frame);
    Eigen::Vector2d p = wave.midline(s, t);
    p.x() += plan.v_x_m_s * (frame / o.fps);
    return p;
  };
  // The extent of the whole path sets the scale (unless given) and centres it in the image.
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  const int step = std::max(1, o.frames / 200);
  for (int k = 0; k < o.frames; k += step) {
    for (int i = 0; i <= 20; ++i) {
      const Eigen::Vector2d p = lab(length_m * i / 20.0, k);
      x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
      y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
    }
  }
  const Eigen::Vector2d last = lab(0.0, o.frames - 1);
  x1 = std::max(x1, last.x());
  const double pad_m = o.body_width_mm * 1e-3;
  if (o.px_per_mm > 0) {
    plan.px_per_mm = o.px_per_mm;
  } else {
    const double margin_px = 3 * o.marker_diameter_px + 6;
    const double sx = (o.width - 2 * margin_px) / (x1 - x0 + pad_m);
    const double sy = (o.height - 2 * margin_px) / (y1 - y0 + pad_m);
    plan.px_per_mm = std::min(sx, sy) * 1e-3;
    if (!(plan.px_per_mm > 0)) bad_option("--size", o.width, "room for the animal's path");
  }
  const double px_per_m = plan.px_per_mm * 1e3;
  // Lab origin at the image position that centres the path; lab y up is image y down.
  plan.origin_px = {0.5 * (o.width - 1) - 0.5 * (x0 + x1) * px_per_m,
                    0.5 * (o.height - 1) + 0.5 * (y0 + y1) * px_per_m};
  const Eigen::Vector2d centre(0.5 * (o.width - 1), 0.5 * (o.height - 1));
  const double corner2 = centre.squaredNorm();
  auto to_image = [&](const Eigen::Vector2d& p) {
    return distort(Eigen::Vector2d(plan.origin_px.x() + p.x() * px_per_m,
                                   plan.origin_px.y() - p.y() * px_per_m),
                   centre, corner2, o.distortion);
  };

  const int n = o.markers;
  plan.truth_x_px.resize(o.frames, n);
  plan.truth_y_px.resize(o.frames, n);
  plan.truth_x_m.resize(o.frames, n);
  plan.truth_y_m.resize(o.frames, n);
  plan.scenes.resize(std::size_t(o.frames));
  // Midline sampled every ~1.5 px of arc.
  const int samples = std::clamp(int(length_m * px_per_m / 1.5), 16, 400);
  const double half_width_px = 0.5 * o.body_width_mm * plan.px_per_mm;
  for (int k = 0; k < o.frames; ++k) {
    XrayScene& scene = plan.scenes[std::size_t(k)];
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector2d p = lab(plan.marker_s_m[std::size_t(j)], k);
      const Eigen::Vector2d q = to_image(p);
      plan.truth_x_m(k, j) = p.x();
      plan.truth_y_m(k, j) = p.y();
      plan.truth_x_px(k, j) = q.x();
      plan.truth_y_px(k, j) = q.y();
      scene.markers_px.push_back(q);
    }
    for (int i = 0; i <= samples; ++i) {
      const double u = double(i) / samples;
      scene.midline_px.push_back(to_image(lab(u * length_m, k)));
      scene.body_half_width_px.push_back(half_width_px * width_profile(u));
    }
  }
  return plan;
}

XraySynthesis write_synthetic_xray(const fs::path& directory, const XraySynthOptions& options) {
  validate(options);  // bad options are refused before the folder is looked at
  core::AtomicDirectory folder(directory);
  XraySynthesis plan = render_synthetic_xray(folder.staging(), options);
  folder.commit();
  return plan;
}

XraySynthesis render_synthetic_xray(const fs::path& directory, const XraySynthOptions& options) {
  XraySynthesis plan = plan_xray(options);
  const XrayImager imager(options);
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec || !fs::is_directory(directory)) {
    throw core::InputError(directory.string(), "--out", ec ? ec.message() : "not a folder",
                           "a folder that can be created");
  }

  // The video: FFV1 (lossless) in AVI, 8-bit grey. FFmpeg picks the container from the file name,
  // so frames go to a staging file named *.avi that then becomes the atomic output's temporary.
  core::AtomicOutput video_out(directory / "xray.avi");
  const fs::path staging =
      directory / fmt::format(".xray-staging-{}.avi", static_cast<long>(::getpid()));
  {
    cv::VideoWriter writer(staging.string(), cv::CAP_FFMPEG,
                           cv::VideoWriter::fourcc('F', 'F', 'V', '1'), options.fps,
                           cv::Size(options.width, options.height), false);
    if (!writer.isOpened()) {
      fs::remove(staging, ec);
      throw core::InputError(staging.string(), "video writer", "FFV1/AVI not available",
                             "OpenCV built with FFmpeg");
    }
    for (int k = 0; k < options.frames; ++k) {
      writer.write(imager.render(plan.scenes[std::size_t(k)], k));
    }
  }
  fs::rename(staging, video_out.temporary_path(), ec);
  if (ec) {
    fs::remove(staging, ec);
    throw core::InputError((directory / "xray.avi").string(), "video", "cannot be moved into place",
                           "a writable folder");
  }

  const core::BodyWave& wave = plan.wave;
  const double px_per_m = plan.px_per_mm * 1e3;
  core::TrialOutput trial(directory / "trial.h5", /*keep_existing=*/false);
  auto& file = trial.file();
  core::TrialMeta meta;
  meta.animal = "synthetic";
  meta.trial = fmt::format("synth xray seed {}", options.seed);
  meta.body_length_m = wave.length_m();
  meta.svl_m = 0.6 * wave.length_m();  // a sandfish's tail is about 40 % of its length
  meta.medium = "synthetic";
  meta.notes = "scincus synth xray: rendered video with known marker positions";
  core::write_meta(file, meta);
  core::XrayInfo xray;
  xray.source_path = "xray.avi";
  xray.fps = options.fps;
  xray.px_per_m = px_per_m;
  xray.frame_count = options.frames;
  xray.width = options.width;
  xray.height = options.height;
  core::write_xray(file, xray);

  const int frames = options.frames, n = options.markers;
  file.ensure_group("/truth");
  std::vector<double> interleaved(std::size_t(frames) * std::size_t(n) * 2);
  for (int k = 0; k < frames; ++k) {
    for (int j = 0; j < n; ++j) {
      interleaved[(std::size_t(k) * std::size_t(n) + std::size_t(j)) * 2] = plan.truth_x_m(k, j);
      interleaved[(std::size_t(k) * std::size_t(n) + std::size_t(j)) * 2 + 1] =
          plan.truth_y_m(k, j);
    }
  }
  file.write_doubles("/truth/markers", interleaved.data(),
                     {std::uint64_t(frames), std::uint64_t(n), 2}, "m");
  core::write_matrix(file, "/truth/markers_x_px", plan.truth_x_px, "px");
  core::write_matrix(file, "/truth/markers_y_px", plan.truth_y_px, "px");
  core::write_vector(file, "/truth/marker_s_m", plan.marker_s_m, "m");
  const std::pair<const char*, double> wave_attributes[] = {
      {"A_m", wave.amplitude_m()},
      {"lambda_m", wave.lambda_m()},
      {"f_hz", wave.f_hz()},
      {"v_w_m_s", wave.wave_speed_m_s()},
      {"v_x_m_s", plan.v_x_m_s},
      {"eta", options.eta},
      {"a_over_lambda", options.a_over_lambda},
      {"xi", options.xi},
      {"body_length_m", wave.length_m()},
      {"px_per_m", px_per_m},
      {"marker_depth", imager.marker_depth()},
      {"phase_s", options.phase_s}};
  for (const auto& [name, value] : wave_attributes) file.write_attribute("/truth", name, value);
  file.write_attribute("/truth", "lab_origin_x_px", plan.origin_px.x());
  file.write_attribute("/truth", "lab_origin_y_px", plan.origin_px.y());
  core::write_settings(file, "/truth/settings", options);

  nlohmann::json truth;
  truth["generator"] = "scincus synth xray";
  truth["settings"] = core::settings_to_json(options);
  truth["wave"] = {{"A_mm", wave.amplitude_m() * 1e3},
                   {"lambda_mm", wave.lambda_m() * 1e3},
                   {"f_hz", wave.f_hz()},
                   {"v_w_mm_s", wave.wave_speed_m_s() * 1e3},
                   {"v_x_mm_s", plan.v_x_m_s * 1e3},
                   {"eta", options.eta},
                   {"a_over_lambda", options.a_over_lambda},
                   {"xi", options.xi},
                   {"body_length_mm", options.body_length_mm}};
  truth["fps"] = options.fps;
  truth["px_per_mm"] = plan.px_per_mm;
  truth["frames"] = frames;
  truth["markers"] = n;
  truth["width"] = options.width;
  truth["height"] = options.height;
  truth["marker_diameter_px"] = options.marker_diameter_px;
  truth["marker_s_mm"] = nlohmann::json::array();
  for (double s : plan.marker_s_m) truth["marker_s_mm"].push_back(s * 1e3);
  truth["lab_origin_px"] = {plan.origin_px.x(), plan.origin_px.y()};
  truth["pixel_convention"] = "centre of the top-left pixel at (0,0), x right, y down";
  nlohmann::json positions = nlohmann::json::array();
  for (int k = 0; k < frames; ++k) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < n; ++j) row.push_back({plan.truth_x_px(k, j), plan.truth_y_px(k, j)});
    positions.push_back(std::move(row));
  }
  truth["markers_px"] = std::move(positions);
  core::AtomicOutput json_out(directory / "truth.json");
  {
    std::ofstream stream(json_out.temporary_path());
    stream << truth.dump(1) << "\n";
    if (!stream) {
      throw core::InputError((directory / "truth.json").string(), "file", "cannot be written",
                             "a writable folder");
    }
  }
  trial.commit();
  video_out.commit();
  json_out.commit();
  return plan;
}

}  // namespace scincus::tracking
