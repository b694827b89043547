#include "tracking/marker_detection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <ceres/ceres.h>
#include <fmt/format.h>
#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"

namespace scincus::tracking {
namespace {

[[noreturn]] void bad_option(const std::string& name, double value, const std::string& rule) {
  throw core::InputError("", name, core::format_value(value), rule);
}

// Robust noise level of the band-passed image: median and 1.4826 · MAD over a sparse pixel grid
// (markers cover a small fraction of the frame, so they barely move either statistic).
void robust_level(const cv::Mat& image, double& median, double& sd) {
  std::vector<float> values;
  // ~4096 samples: the MAD's relative standard error is then ≈ 2 %.
  const int step = std::max(1, int(std::sqrt(double(image.total()) / 4096.0)));
  values.reserve(image.total() / std::size_t(step * step) + 16);
  for (int y = step / 2; y < image.rows; y += step) {
    const auto* row = image.ptr<float>(y);
    for (int x = (y / step) % step; x < image.cols; x += step) values.push_back(row[x]);
  }
  if (values.empty()) {
    median = 0, sd = 1;
    return;
  }
  auto mid = values.begin() + std::ptrdiff_t(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  median = *mid;
  for (auto& v : values) v = std::abs(v - float(median));
  std::nth_element(values.begin(), mid, values.end());
  sd = std::max(1.4826 * double(*mid), 1e-12);
}

// c = a exp(−((x−x0)² + (y−y0)²) / (2 s²)) + b over a window of pixels, as one residual block
// with the analytic Jacobian (one block per pixel with automatic derivatives cost ~10× more).
class GaussianSpotResidual final : public ceres::CostFunction {
 public:
  GaussianSpotResidual(std::vector<double> x, std::vector<double> y, std::vector<double> value)
      : x_(std::move(x)), y_(std::move(y)), value_(std::move(value)) {
    set_num_residuals(int(x_.size()));
    mutable_parameter_block_sizes()->push_back(5);
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* p = parameters[0];
    const double inv_s2 = 1.0 / (p[2] * p[2]);
    for (std::size_t i = 0; i < x_.size(); ++i) {
      const double dx = x_[i] - p[0], dy = y_[i] - p[1];
      const double r2 = dx * dx + dy * dy;
      const double g = std::exp(-0.5 * r2 * inv_s2);
      residuals[i] = p[3] * g + p[4] - value_[i];
      if (jacobians && jacobians[0]) {
        double* J = jacobians[0] + 5 * i;
        const double ag = p[3] * g;
        J[0] = ag * dx * inv_s2;
        J[1] = ag * dy * inv_s2;
        J[2] = ag * r2 * inv_s2 / p[2];
        J[3] = g;
        J[4] = 1.0;
      }
    }
    return true;
  }

 private:
  std::vector<double> x_, y_, value_;
};

}  // namespace

std::string_view to_string(LocalizationMethod method) {
  switch (method) {
    case LocalizationMethod::gaussian:
      return "gaussian";
    case LocalizationMethod::model:
      return "model";
    case LocalizationMethod::centroid:
      break;
  }
  return "centroid";
}

std::string_view to_string(MarkerProfile profile) {
  switch (profile) {
    case MarkerProfile::disc:
      return "disc";
    case MarkerProfile::adaptive:
      return "auto";
    case MarkerProfile::gaussian:
      break;
  }
  return "gaussian";
}

bool parse(std::string_view text, MarkerProfile& profile) {
  if (text == "gaussian") {
    profile = MarkerProfile::gaussian;
  } else if (text == "disc") {
    profile = MarkerProfile::disc;
  } else if (text == "auto") {
    profile = MarkerProfile::adaptive;
  } else {
    return false;
  }
  return true;
}

bool parse(std::string_view text, LocalizationMethod& method) {
  if (text == "centroid") {
    method = LocalizationMethod::centroid;
  } else if (text == "gaussian") {
    method = LocalizationMethod::gaussian;
  } else if (text == "model") {
    method = LocalizationMethod::model;
  } else {
    return false;
  }
  return true;
}

double DetectionOptions::effective_bandpass_sigma() const {
  if (bandpass_sigma_px > 0) return bandpass_sigma_px;
  const double r = 0.5 * marker_diameter_px;
  return std::sqrt(r * r / 4 + 0.64);
}
double DetectionOptions::effective_background_sigma() const {
  return background_sigma_px > 0 ? background_sigma_px : 3.0 * marker_diameter_px;
}
double DetectionOptions::effective_window_sigma() const {
  return window_sigma_px > 0 ? window_sigma_px : 0.5 * marker_diameter_px;
}
double DetectionOptions::marker_sigma() const {
  // A uniform disc of radius R has variance R²/4 per axis: the Gaussian of that variance,
  // blurred by the imaging chain's ~0.8 px.
  const double r = 0.5 * marker_diameter_px;
  return std::sqrt(r * r / 4 + 0.64);
}

void validate(const DetectionOptions& o) {
  if (!(o.marker_diameter_px >= 1.5 && o.marker_diameter_px <= 64)) {
    bad_option("--marker-diameter-px", o.marker_diameter_px, "between 1.5 and 64");
  }
  if (!(o.bandpass_sigma_px >= 0)) bad_option("bandpass_sigma_px", o.bandpass_sigma_px, ">= 0");
  if (!(o.background_sigma_px >= 0)) {
    bad_option("background_sigma_px", o.background_sigma_px, ">= 0");
  }
  if (!(o.threshold_snr > 0)) bad_option("threshold_snr", o.threshold_snr, "positive");
  if (!(o.window_sigma_px >= 0)) bad_option("window_sigma_px", o.window_sigma_px, ">= 0");
  if (o.max_iterations < 1) bad_option("max_iterations", o.max_iterations, "at least 1");
  if (!(o.tolerance_px > 0)) bad_option("tolerance_px", o.tolerance_px, "positive");
  if (!(o.min_likeness >= 0 && o.min_likeness <= 1)) {
    bad_option("--min-likeness", o.min_likeness, "between 0 and 1");
  }
  if (!(o.min_significance >= 0)) bad_option("min_significance", o.min_significance, ">= 0");
}

namespace {

// Gaussian kernel of SD sigma, 2 ceil(3 sigma) + 1 taps (at least 3), as a CV_32F column.
cv::Mat gaussian_kernel(double sigma) {
  const int half = std::max(1, int(std::ceil(3.0 * sigma)));
  return cv::getGaussianKernel(2 * half + 1, sigma, CV_32F);
}

// Frame to CV_32F (no copy when it already is).
cv::Mat as_float(const cv::Mat& image) {
  if (image.depth() == CV_32F) return image;
  cv::Mat f;
  image.convertTo(f, CV_32F);
  return f;
}

// A full-frame CV_32F buffer from this thread's pool: one no PreparedFrame holds any more (its
// reference count back to the pool's own), else a new one. Reusing them spares the page faults
// of a fresh megabyte per frame, of which the lazy tiles touch only a little.
cv::Mat pooled_buffer(cv::Size size) {
  thread_local std::vector<cv::Mat> pool;
  for (auto& m : pool) {
    if (m.size() == size && m.u != nullptr && m.u->refcount == 1) return m;
  }
  if (pool.size() >= 8) pool.erase(pool.begin());
  pool.emplace_back(size, CV_32F);
  return pool.back();
}

template <class Pixel>
void laplacian_residuals(const cv::Mat& f, const cv::Mat& background, const cv::Mat& usable,
                         std::vector<float>& values) {
  const double sx = double(background.cols) / f.cols, sy = double(background.rows) / f.rows;
  const int step = std::max(1, int(std::sqrt(double(f.total()) / 8192.0)));
  values.reserve(f.total() / std::size_t(step * step) + 16);
  for (int y = 1; y + 1 < f.rows; y += step) {
    const auto* up = f.ptr<Pixel>(y - 1);
    const auto* row = f.ptr<Pixel>(y);
    const auto* down = f.ptr<Pixel>(y + 1);
    const auto* b = background.ptr<float>(std::min(background.rows - 1, int(y * sy)));
    const auto* m = usable.empty() ? nullptr : usable.ptr<unsigned char>(y);
    for (int x = 1 + (y / step) % step; x + 1 < f.cols; x += step) {
      if (m && !m[x]) continue;
      const float level = b[std::min(background.cols - 1, int(x * sx))];
      if (!(level > 0)) continue;
      const float r = float(row[x]) - 0.25f * (float(row[x - 1]) + float(row[x + 1]) +
                                               float(up[x]) + float(down[x]));
      values.push_back(std::abs(r / level));
    }
  }
}

// Per-pixel noise SD of the contrast 1 − I / B: the 4-neighbour Laplacian residual
// I − mean(neighbours) of white noise has variance 1.25 σ², so σ = 1.4826 MAD / √1.25, over a
// sparse grid of pixels inside the field (structure larger than a pixel barely enters it). Read
// in the frame's own type: converting the whole frame for a sparse grid cost more than the rest.
double pixel_noise(const cv::Mat& frame, const cv::Mat& background, const cv::Mat& usable) {
  std::vector<float> values;
  switch (frame.depth()) {
    case CV_8U:
      laplacian_residuals<unsigned char>(frame, background, usable, values);
      break;
    case CV_16U:
      laplacian_residuals<unsigned short>(frame, background, usable, values);
      break;
    case CV_32F:
      laplacian_residuals<float>(frame, background, usable, values);
      break;
    default:
      laplacian_residuals<float>(as_float(frame), background, usable, values);
  }
  if (values.empty()) return 1e-3;
  auto mid = values.begin() + std::ptrdiff_t(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return std::max(1.4826 * double(*mid) / std::sqrt(1.25), 1e-6);
}

}  // namespace

namespace {
constexpr double kImagingBlurPx = 0.8;  // the imaging chain's blur SD, as in marker_sigma()
}  // namespace

double MarkerDetector::profile_reach_px() const {
  const double h = std::ceil(0.5 * options_.marker_diameter_px + 2 * options_.marker_sigma()) + 1;
  return std::sqrt(2.0) * h + 1;  // a score window's corner
}

MarkerDetector::MarkerDetector(const DetectionOptions& options) : options_(options) {
  validate(options_);
  const double d = options_.marker_diameter_px;
  // disc: the projection of an opaque bead, a disc blurred by the imaging chain (spot_profile.hpp).
  // Least squares with this template and its derivatives is the matched estimator of the bead's
  // centre, where the Gaussian of marker_sigma() is not (its shape differs from a flat-topped
  // disc, which costs efficiency against the Cramér–Rao bound).
  if (options_.marker_profile == MarkerProfile::disc) {
    position_profile_.emplace(0.5 * d, kImagingBlurPx, profile_reach_px());
  }
  const double sigma = options_.effective_bandpass_sigma();
  bandpass_kernel_ = gaussian_kernel(sigma);
  // pyrDown's 5-tap kernel has variance 1 px² at its input scale; the search band-pass adds the
  // rest, so the search image is the full-resolution band-pass sampled at every second pixel.
  search_scale_ = d >= 4.0 ? 2 : 1;
  search_kernel_ = search_scale_ == 1
                       ? bandpass_kernel_
                       : gaussian_kernel(std::sqrt(std::max(sigma * sigma - 1.0, 0.25)) / 2.0);
  const double surround = 3.0 * sigma;
  surround_kernel_ =
      search_scale_ == 1
          ? gaussian_kernel(surround)
          : gaussian_kernel(std::sqrt(std::max(surround * surround - 1.0, 0.25)) / 2.0);
  background_scale_ = 2;
  while (2 * background_scale_ <= d && background_scale_ < 16) background_scale_ *= 2;
  background_scale_ = std::max(background_scale_, search_scale_);
}

namespace {
[[noreturn]] void bad_frame(const cv::Mat& frame) {
  throw core::InputError("", "frame", frame.empty() ? "empty" : "several channels",
                         "one grey channel");
}
}  // namespace

cv::Mat MarkerDetector::estimate_background(const cv::Mat& level) const {
  const double d = options_.marker_diameter_px;
  // Background: pyramid down to background_scale_, a grey closing that fills dark features
  // narrower than the structuring element (the markers but not the soft-tissue body), then further
  // down the pyramid while a level stays finer than the background's SD, and a Gaussian for the
  // rest of that SD (pyrDown from scale s adds variance s² px²).
  cv::Mat small = level;
  int scale = search_scale_;
  while (scale < background_scale_ && small.cols >= 16 && small.rows >= 16) {
    cv::pyrDown(small, small);
    scale *= 2;
  }
  cv::Mat background = as_float(small);
  if (background.data == level.data) background = background.clone();
  const double d_small = d / scale;
  const int k = 2 * int(std::ceil(0.5 * d_small)) + 1;  // odd, wider than the marker
  cv::morphologyEx(background, background, cv::MORPH_CLOSE,
                   cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));
  // Smoothing of the closed background, full-resolution px: half the background SD (the closing
  // has removed the markers already; a tighter background follows the body's edges).
  const double bg_sigma = 0.5 * options_.effective_background_sigma();
  double variance = 0.0;
  while (2.0 * scale <= bg_sigma && background.cols >= 16 && background.rows >= 16) {
    cv::pyrDown(background, background);
    variance += double(scale) * scale;
    scale *= 2;
  }
  const double rest = std::sqrt(std::max(bg_sigma * bg_sigma - variance, 0.0)) / scale;
  if (rest > 0.3) cv::GaussianBlur(background, background, cv::Size(), rest);
  return background;
}

namespace {
void check_frame(const cv::Mat& frame, const cv::Mat& usable) {
  if (frame.empty() || frame.channels() != 1) bad_frame(frame);
  if (!usable.empty() && (usable.size() != frame.size() || usable.type() != CV_8U)) {
    throw core::InputError(
        "", "field of view", fmt::format("{}x{} mask", usable.cols, usable.rows),
        fmt::format("a CV_8U mask of the frame's size {}x{}", frame.cols, frame.rows));
  }
}
}  // namespace

PreparedFrame MarkerDetector::prepare_windows(const cv::Mat& frame, const cv::Mat& usable,
                                              const PreparedFrame& reference) const {
  cv::Mat level;
  PreparedFrame prepared = prepare_background(frame, usable, level);
  prepared.median_ = reference.median_;
  prepared.noise_sd_ = reference.noise_sd_;
  const int tile = PreparedFrame::kTile;
  prepared.tiles_x_ = (frame.cols + tile - 1) / tile;
  prepared.tiles_y_ = (frame.rows + tile - 1) / tile;
  const std::size_t tiles = std::size_t(prepared.tiles_x_) * std::size_t(prepared.tiles_y_);
  prepared.contrast_ = pooled_buffer(frame.size());
  prepared.bandpass_ = pooled_buffer(frame.size());
  prepared.contrast_done_.assign(tiles, 0);
  prepared.bandpass_done_.assign(tiles, 0);
  return prepared;
}

PreparedFrame MarkerDetector::prepare_background(const cv::Mat& frame, const cv::Mat& usable,
                                                 cv::Mat& level) const {
  check_frame(frame, usable);
  PreparedFrame prepared;
  prepared.image_ = frame;
  prepared.usable_ = usable;
  prepared.kernel_ = bandpass_kernel_;
  // Search level: the frame, or one pyrDown of it.
  if (search_scale_ == 2) {
    cv::pyrDown(frame, level);
  } else {
    level = frame;
  }
  prepared.background_ = estimate_background(level);
  prepared.background_scale_x_ = double(frame.cols) / prepared.background_.cols;
  prepared.background_scale_y_ = double(frame.rows) / prepared.background_.rows;
  prepared.pixel_noise_ = pixel_noise(frame, prepared.background_, usable);
  return prepared;
}

PreparedFrame MarkerDetector::prepare(const cv::Mat& frame, const cv::Mat& usable) const {
  cv::Mat level;
  PreparedFrame prepared = prepare_background(frame, usable, level);
  const cv::Mat background = prepared.background_;
  const double d = options_.marker_diameter_px;

  // Search band-pass: contrast at the search level, low-passed.
  cv::Mat level_background;
  cv::resize(background, level_background, level.size(), 0, 0, cv::INTER_LINEAR);
  cv::Mat contrast = as_float(level);
  if (contrast.data == frame.data) contrast = contrast.clone();
  for (int y = 0; y < contrast.rows; ++y) {
    auto* ci = contrast.ptr<float>(y);
    const auto* bi = level_background.ptr<float>(y);
    for (int x = 0; x < contrast.cols; ++x) ci[x] = bi[x] > 0 ? 1.0f - ci[x] / bi[x] : 0.0f;
  }
  cv::Mat search;
  cv::sepFilter2D(contrast, search, CV_32F, search_kernel_, search_kernel_);
  double median = 0, sd = 1;
  robust_level(search, median, sd);
  prepared.median_ = median;
  prepared.noise_sd_ = sd;
  // Candidate image: the band-pass less its surround (the contrast low-passed by 3 σ), a
  // difference of Gaussians. Grain and shading coarser than a marker, which the background
  // estimate leaves in the contrast, largely cancel in it; a marker's peak keeps most of its
  // height. Its own robust noise level sets the threshold.
  cv::Mat peaks_image;
  cv::sepFilter2D(contrast, peaks_image, CV_32F, surround_kernel_, surround_kernel_);
  peaks_image = search - peaks_image;
  double peaks_median = 0, peaks_sd = 1;
  robust_level(peaks_image, peaks_median, peaks_sd);

  const int tile = PreparedFrame::kTile;
  prepared.tiles_x_ = (frame.cols + tile - 1) / tile;
  prepared.tiles_y_ = (frame.rows + tile - 1) / tile;
  const std::size_t tiles = std::size_t(prepared.tiles_x_) * std::size_t(prepared.tiles_y_);
  if (search_scale_ == 1) {
    // The search images are the full-resolution ones.
    prepared.contrast_ = contrast;
    prepared.bandpass_ = search - median;
    prepared.contrast_done_.assign(tiles, 1);
    prepared.bandpass_done_.assign(tiles, 1);
  } else {
    prepared.contrast_ = pooled_buffer(frame.size());
    prepared.bandpass_ = pooled_buffer(frame.size());
    prepared.contrast_done_.assign(tiles, 0);
    prepared.bandpass_done_.assign(tiles, 0);
  }

  // Candidates: blob-like local maxima above the threshold.
  const float threshold = float(peaks_median + options_.threshold_snr * peaks_sd);
  const int r = std::max(1, int(std::lround(0.5 * d / search_scale_)));
  // tr² / det of a 2 × 2 Hessian with eigenvalue ratio e is (e + 1)² / e.
  const double e = options_.max_elongation;
  const double max_tr2_det = (e + 1) * (e + 1) / e;
  for (int y = 0; y < peaks_image.rows; ++y) {
    const auto* row = peaks_image.ptr<float>(y);
    for (int x = 0; x < peaks_image.cols; ++x) {
      const float v = row[x];
      if (v <= threshold) continue;
      bool is_max = true;
      for (int yy = std::max(0, y - r); yy <= std::min(peaks_image.rows - 1, y + r) && is_max;
           ++yy) {
        const auto* other = peaks_image.ptr<float>(yy);
        for (int xx = std::max(0, x - r); xx <= std::min(peaks_image.cols - 1, x + r); ++xx) {
          // Ties go to the first in raster order, so a flat top yields one peak.
          const bool before = yy < y || (yy == y && xx < x);
          if (other[xx] > v || (before && other[xx] == v)) {
            is_max = false;
            break;
          }
        }
      }
      if (!is_max) continue;
      if (!usable.empty() &&
          !usable.at<unsigned char>(std::min(usable.rows - 1, y * search_scale_),
                                    std::min(usable.cols - 1, x * search_scale_))) {
        continue;  // outside the field of view
      }
      if (x > 0 && y > 0 && x + 1 < peaks_image.cols && y + 1 < peaks_image.rows) {
        const auto* up = peaks_image.ptr<float>(y - 1);
        const auto* down = peaks_image.ptr<float>(y + 1);
        const double dxx = double(row[x + 1]) + row[x - 1] - 2.0 * v;
        const double dyy = double(down[x]) + up[x] - 2.0 * v;
        const double dxy = 0.25 * (double(down[x + 1]) - down[x - 1] - up[x + 1] + up[x - 1]);
        const double det = dxx * dyy - dxy * dxy, tr = dxx + dyy;
        if (!(det > 0) || tr * tr > max_tr2_det * det) continue;  // saddle or ridge
      }
      prepared.peaks_.push_back({float(v - peaks_median), x * search_scale_, y * search_scale_});
    }
  }
  std::sort(prepared.peaks_.begin(), prepared.peaks_.end(), [](const auto& a, const auto& b) {
    return a.value != b.value ? a.value > b.value : (a.y != b.y ? a.y < b.y : a.x < b.x);
  });
  return prepared;
}

bool PreparedFrame::usable(double x_px, double y_px) const {
  return usable_.empty() ||
         usable_.at<unsigned char>(std::clamp(int(std::lround(y_px)), 0, rows() - 1),
                                   std::clamp(int(std::lround(x_px)), 0, cols() - 1)) != 0;
}

const cv::Mat& PreparedFrame::bandpass(cv::Rect rect) const {
  ensure(bandpass_done_, rect, true);
  return bandpass_;
}

const cv::Mat& PreparedFrame::contrast(cv::Rect rect) const {
  ensure(contrast_done_, rect, false);
  return contrast_;
}

void PreparedFrame::ensure(std::vector<unsigned char>& done, cv::Rect rect, bool bandpass) const {
  rect &= cv::Rect(0, 0, cols(), rows());
  if (rect.empty()) return;
  const int tx0 = rect.x / kTile, tx1 = (rect.x + rect.width - 1) / kTile;
  const int ty0 = rect.y / kTile, ty1 = (rect.y + rect.height - 1) / kTile;
  bool missing = false;
  for (int ty = ty0; ty <= ty1 && !missing; ++ty) {
    for (int tx = tx0; tx <= tx1; ++tx) {
      if (!done[std::size_t(ty * tiles_x_ + tx)]) {
        missing = true;
        break;
      }
    }
  }
  if (!missing) return;
  const cv::Rect tiles =
      cv::Rect(tx0 * kTile, ty0 * kTile, (tx1 - tx0 + 1) * kTile, (ty1 - ty0 + 1) * kTile) &
      cv::Rect(0, 0, cols(), rows());
  if (bandpass) {
    // The filter of a sub-matrix reads its halo from the parent matrix (OpenCV extrapolates
    // only beyond the parent's edge), so the halo's contrast must be there.
    const int halo = kernel_.rows / 2;
    ensure(
        contrast_done_,
        cv::Rect(tiles.x - halo, tiles.y - halo, tiles.width + 2 * halo, tiles.height + 2 * halo),
        false);
    cv::Mat out = bandpass_(tiles);
    cv::sepFilter2D(contrast_(tiles), out, CV_32F, kernel_, kernel_, cv::Point(-1, -1), -median_);
  } else {
    fill_contrast(tiles);
  }
  for (int ty = ty0; ty <= ty1; ++ty) {
    for (int tx = tx0; tx <= tx1; ++tx) done[std::size_t(ty * tiles_x_ + tx)] = 1;
  }
}

void PreparedFrame::fill_contrast(cv::Rect rect) const {
  // 1 − I / B with B interpolated bilinearly from the background as cv::resize does
  // (INTER_LINEAR: source coordinate (x + 0.5) / scale − 0.5, clamped).
  const cv::Mat values = as_float(image_(rect));
  const int bw = background_.cols, bh = background_.rows;
  std::vector<int> x0(std::size_t(rect.width));
  std::vector<float> fx(std::size_t(rect.width));
  for (int i = 0; i < rect.width; ++i) {
    const double sx = std::clamp((rect.x + i + 0.5) / background_scale_x_ - 0.5, 0.0, bw - 1.0);
    x0[std::size_t(i)] = std::min(int(sx), bw - 2 >= 0 ? bw - 2 : 0);
    fx[std::size_t(i)] = float(sx - x0[std::size_t(i)]);
  }
  for (int j = 0; j < rect.height; ++j) {
    const double sy = std::clamp((rect.y + j + 0.5) / background_scale_y_ - 0.5, 0.0, bh - 1.0);
    const int y0 = std::min(int(sy), std::max(0, bh - 2));
    const float fy = float(sy - y0);
    const auto* b0 = background_.ptr<float>(y0);
    const auto* b1 = background_.ptr<float>(std::min(y0 + 1, bh - 1));
    const auto* v = values.ptr<float>(j);
    auto* c = contrast_.ptr<float>(rect.y + j) + rect.x;
    for (int i = 0; i < rect.width; ++i) {
      const int a = x0[std::size_t(i)], a1 = std::min(a + 1, bw - 1);
      const float t = fx[std::size_t(i)];
      const float top = b0[a] + t * (b0[a1] - b0[a]);
      const float bottom = b1[a] + t * (b1[a1] - b1[a]);
      const float b = top + fy * (bottom - top);
      c[i] = b > 0 ? 1.0f - v[i] / b : 0.0f;
    }
  }
}

std::vector<Detection> MarkerDetector::detect(const PreparedFrame& frame, int max_count) const {
  // Marker model at each candidate peak first (cheap: one small least-squares fit), so that the
  // localization is spent only on marker-like candidates, in order of how marker-like.
  struct Candidate {
    double rank;
    double x, y;
  };
  std::vector<Candidate> ranked;
  ranked.reserve(frame.peaks_.size());
  for (const auto& peak : frame.peaks_) {
    const MarkerScore s = score(frame, peak.x, peak.y);
    if (s.likeness < options_.min_likeness || s.significance < options_.min_significance) continue;
    ranked.push_back({s.significance * s.likeness, peak.x + s.shift_x_px, peak.y + s.shift_y_px});
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const Candidate& a, const Candidate& b) { return a.rank > b.rank; });
  std::vector<Detection> detections;
  const double min_separation = 0.5 * options_.marker_diameter_px;
  for (const auto& candidate : ranked) {
    if (max_count > 0 && int(detections.size()) >= max_count) break;
    Detection detection = localize(frame, candidate.x, candidate.y);
    if (detection.likeness < options_.min_likeness ||
        detection.significance < options_.min_significance) {
      continue;  // the localized position is not marker-like after all
    }
    if (!frame.usable_.empty() &&
        !frame.usable_.at<unsigned char>(
            std::clamp(int(std::lround(detection.y_px)), 0, frame.rows() - 1),
            std::clamp(int(std::lround(detection.x_px)), 0, frame.cols() - 1))) {
      continue;
    }
    // Two search peaks on one marker converge to the same place: keep the stronger.
    bool duplicate = false;
    for (const auto& other : detections) {
      duplicate = duplicate || std::hypot(other.x_px - detection.x_px,
                                          other.y_px - detection.y_px) < min_separation;
    }
    if (duplicate) continue;
    detections.push_back(detection);
  }
  return detections;
}

MarkerScore MarkerDetector::score(const PreparedFrame& frame, double x_px, double y_px) const {
  // Two passes: the first-order shift terms are exact only near the spot's centre, so a
  // candidate more than a third of a pixel off is scored again where the first pass put it.
  MarkerScore s = score_once(frame, x_px, y_px);
  const double shift = std::hypot(s.shift_x_px, s.shift_y_px);
  if (s.likeness > 0 && shift > 0.33 && shift < 0.5 * options_.marker_diameter_px) {
    const MarkerScore again = score_once(frame, x_px + s.shift_x_px, y_px + s.shift_y_px);
    if (again.likeness > 0) {
      const double sx = s.shift_x_px, sy = s.shift_y_px;
      s = again;
      s.shift_x_px += sx, s.shift_y_px += sy;
    }
  }
  return s;
}

MarkerScore MarkerDetector::score_once(const PreparedFrame& frame, double x_px, double y_px,
                                       const SpotProfile* profile) const {
  // Least squares of the contrast c on the basis 1, u, v, g, g u / σ², g v / σ² (u, v offsets
  // from (x, y); g the Gaussian spot of SD σ; the last two are ∂g/∂x0 and ∂g/∂y0, so a small
  // offset of the spot costs nothing). Reference for the construction: a matched filter with a
  // linear background and its derivative templates, scored by an F-test-like energy split.
  MarkerScore result;
  const double sigma = options_.marker_sigma();
  const double r = 0.5 * options_.marker_diameter_px;
  const int h = int(std::ceil(r + 2 * sigma)) + 1;
  const int cx = int(std::lround(x_px)), cy = int(std::lround(y_px));
  const cv::Rect window =
      cv::Rect(cx - h, cy - h, 2 * h + 1, 2 * h + 1) & cv::Rect(0, 0, frame.cols(), frame.rows());
  // At the image edge a clipped window still fits, as long as most of it is there.
  if (2 * window.area() < (2 * h + 1) * (2 * h + 1)) return result;
  const cv::Mat& c = frame.contrast(window);
  const double inv2 = 1.0 / (2 * sigma * sigma), inv_s2 = 1.0 / (sigma * sigma);
  Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
  double total = 0.0;
  const double scale = 1.0 / h;  // u, v scaled to ±1 for conditioning
  for (int y = window.y; y < window.y + window.height; ++y) {
    const auto* row = c.ptr<float>(y);
    const double v = y - y_px;
    for (int x = window.x; x < window.x + window.width; ++x) {
      const double u = x - x_px;
      const double rho2 = u * u + v * v;
      double g, slope;  // the spot and its ∂/∂x0 over u
      if (profile) {
        profile->at(rho2, g, slope);
      } else {
        g = std::exp(-rho2 * inv2);
        slope = g * inv_s2;
      }
      Eigen::Matrix<double, 6, 1> b;
      b << 1.0, u * scale, v * scale, g, slope * u, slope * v;
      const double value = row[x];
      normal.selfadjointView<Eigen::Lower>().rankUpdate(b);
      rhs += value * b;
      total += value * value;
    }
  }
  const Eigen::Matrix<double, 6, 6> full = normal.selfadjointView<Eigen::Lower>();
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> solver(full);
  if (solver.info() != Eigen::Success) return result;
  const Eigen::Matrix<double, 6, 1> coef = solver.solve(rhs);
  const Eigen::Matrix3d plane_normal = full.topLeftCorner<3, 3>();
  const Eigen::Vector3d plane_coef = plane_normal.ldlt().solve(rhs.head<3>());
  const double n = double(window.area());
  const double rss_full = std::max(0.0, total - coef.dot(rhs));
  const double rss_plane = std::max(rss_full, total - plane_coef.dot(rhs.head<3>()));
  const double a = coef(3);
  if (!std::isfinite(a) || !(a > 0)) return result;  // a bright spot, or nothing
  const double sd = frame.pixel_noise();
  const double explained = rss_plane - rss_full;
  const double nu = n - 6;
  const double structure = std::max(0.0, rss_full - (nu + 2 * std::sqrt(2 * nu)) * sd * sd);
  result.amplitude = a;
  result.residual = rss_full;
  result.likeness = explained / std::max(explained + structure, 1e-300);
  // Standard error of a: σ √[(BᵀB)⁻¹]_aa, from the same factorization.
  const Eigen::Matrix<double, 6, 1> e3 = Eigen::Matrix<double, 6, 1>::Unit(3);
  const double variance = solver.solve(e3)(3);
  result.significance = variance > 0 ? a / (sd * std::sqrt(variance)) : 0.0;
  const double dx = coef(4) / a, dy = coef(5) / a;
  const double limit = 0.5 * options_.marker_diameter_px;
  result.shift_x_px = std::clamp(dx, -limit, limit);
  result.shift_y_px = std::clamp(dy, -limit, limit);
  return result;
}

Detection MarkerDetector::localize(const PreparedFrame& frame, double x_px, double y_px) const {
  Detection detection;
  if (options_.method == LocalizationMethod::model) {
    // From the position given: the band-pass centroid can run off a marker on coarse grain, and
    // the model's own plane makes the centroid's start unnecessary. The centroid is the fallback.
    detection.x_px = x_px;
    detection.y_px = y_px;
    if (!model_fit(frame, detection)) detection = centroid(frame, x_px, y_px);
  } else {
    detection = centroid(frame, x_px, y_px);
    if (options_.method == LocalizationMethod::gaussian) gaussian_fit(frame, detection);
  }
  const int xi = std::clamp(int(std::lround(detection.x_px)), 0, frame.cols() - 1);
  const int yi = std::clamp(int(std::lround(detection.y_px)), 0, frame.rows() - 1);
  detection.snr = frame.bandpass(cv::Rect(xi, yi, 1, 1)).at<float>(yi, xi) / frame.noise_sd();
  const MarkerScore s = score(frame, detection.x_px, detection.y_px);
  detection.likeness = s.likeness;
  detection.significance = s.significance;
  detection.quality = float(s.likeness * (1.0 - std::exp(-std::max(0.0, s.significance) / 10.0)));
  return detection;
}

std::vector<Detection> MarkerDetector::search_near(const PreparedFrame& frame, double x_px,
                                                   double y_px, double radius_px, double min_snr,
                                                   int max_count) const {
  const int r = int(std::ceil(radius_px)) + 1;  // one more for the 3 × 3 comparison
  const int cx = int(std::lround(x_px)), cy = int(std::lround(y_px));
  const cv::Rect area =
      cv::Rect(cx - r, cy - r, 2 * r + 1, 2 * r + 1) & cv::Rect(0, 0, frame.cols(), frame.rows());
  std::vector<Detection> found;
  if (area.empty()) return found;
  const cv::Mat& bp = frame.bandpass(area);
  const float floor = float(min_snr * frame.noise_sd());
  struct Peak {
    float value;
    int x, y;
  };
  std::vector<Peak> peaks;
  for (int y = area.y; y < area.y + area.height; ++y) {
    const auto* row = bp.ptr<float>(y);
    for (int x = area.x; x < area.x + area.width; ++x) {
      const double dx = x - x_px, dy = y - y_px;
      const float v = row[x];
      if (v <= floor || dx * dx + dy * dy > radius_px * radius_px) continue;
      bool is_max = true;
      for (int yy = std::max(area.y, y - 1); yy <= std::min(area.y + area.height - 1, y + 1);
           ++yy) {
        const auto* other = bp.ptr<float>(yy);
        for (int xx = std::max(area.x, x - 1); xx <= std::min(area.x + area.width - 1, x + 1);
             ++xx) {
          const bool before = yy < y || (yy == y && xx < x);
          if (other[xx] > v || (before && other[xx] == v)) is_max = false;
        }
      }
      if (is_max) peaks.push_back({v, x, y});
    }
  }
  std::sort(peaks.begin(), peaks.end(),
            [](const Peak& a, const Peak& b) { return a.value > b.value; });
  for (const auto& peak : peaks) {
    if (int(found.size()) >= max_count) break;
    Detection detection = localize(frame, peak.x, peak.y);
    if (std::hypot(detection.x_px - peak.x, detection.y_px - peak.y) >
        0.5 * options_.marker_diameter_px) {
      detection.x_px = peak.x, detection.y_px = peak.y;  // wandered off a weak peak
    }
    found.push_back(detection);
  }
  return found;
}

Detection MarkerDetector::centroid(const PreparedFrame& frame, double x_px, double y_px) const {
  // Iterative Gaussian-windowed centroid: x ← Σ w_i b_i x_i / Σ w_i b_i with the window w centred
  // on the current estimate. Its fixed point is a stationary point of the band-pass correlated
  // with the window, which for a symmetric marker is its centre (no pixel-locking, unlike a hard
  // circular mask). The window is separable, so its weights cost 2 (2h + 1) exponentials.
  const double sw = options_.effective_window_sigma();
  const double inv2 = 1.0 / (2 * sw * sw);
  const int h = int(std::ceil(2.5 * sw));
  std::vector<double> wx(std::size_t(2 * h + 1)), wy(std::size_t(2 * h + 1));
  double x = x_px, y = y_px;
  for (int it = 0; it < options_.max_iterations; ++it) {
    const int cx = int(std::lround(x)), cy = int(std::lround(y));
    const cv::Rect window =
        cv::Rect(cx - h, cy - h, 2 * h + 1, 2 * h + 1) & cv::Rect(0, 0, frame.cols(), frame.rows());
    if (window.empty()) break;
    const cv::Mat& bp = frame.bandpass(window);
    for (int i = 0; i < window.width; ++i) {
      const double dx = window.x + i - x;
      wx[std::size_t(i)] = std::exp(-dx * dx * inv2);
    }
    for (int j = 0; j < window.height; ++j) {
      const double dy = window.y + j - y;
      wy[std::size_t(j)] = std::exp(-dy * dy * inv2);
    }
    double sum = 0, sx = 0, sy = 0;
    for (int j = 0; j < window.height; ++j) {
      const auto* row = bp.ptr<float>(window.y + j) + window.x;
      const double dy = window.y + j - y;
      double row_sum = 0, row_sx = 0;
      for (int i = 0; i < window.width; ++i) {
        const double w = wx[std::size_t(i)] * row[i];
        row_sum += w;
        row_sx += w * (window.x + i - x);
      }
      sum += wy[std::size_t(j)] * row_sum;
      sx += wy[std::size_t(j)] * row_sx;
      sy += wy[std::size_t(j)] * row_sum * dy;
    }
    if (!(sum > 0)) break;
    double step_x = sx / sum, step_y = sy / sum;
    const double step = std::hypot(step_x, step_y);
    if (step > 0.5 * h) {  // runaway on a noise-dominated window: damp it
      step_x *= 0.5 * h / step, step_y *= 0.5 * h / step;
    }
    x += step_x, y += step_y;
    if (step < options_.tolerance_px) break;
  }
  Detection detection;
  detection.x_px = x;
  detection.y_px = y;
  return detection;
}

bool MarkerDetector::model_fit(const PreparedFrame& frame, Detection& detection) const {
  double x = detection.x_px, y = detection.y_px;
  if (!fit_position(frame, position_profile_ ? &*position_profile_ : nullptr, x, y)) return false;
  detection.x_px = x;
  detection.y_px = y;
  return true;
}

bool MarkerDetector::fit_position(const PreparedFrame& frame, const SpotProfile* profile,
                                  double& x_px, double& y_px, double* residual) const {
  // Gauss–Newton on the spot's centre through the linear model's derivative terms: each pass
  // moves by the estimated shift (a linearization, exact at the fixed point, where the
  // derivative terms vanish: the spot centred on the least-squares optimum).
  const double radius = 0.5 * options_.marker_diameter_px;
  double x = x_px, y = y_px;
  for (int it = 0; it < options_.max_iterations; ++it) {
    const MarkerScore s = score_once(frame, x, y, profile);
    if (!(s.likeness > 0)) return false;  // no dark spot here
    if (residual) *residual = s.residual;
    x += s.shift_x_px, y += s.shift_y_px;
    if (std::hypot(x - x_px, y - y_px) > radius) return false;  // wandered
    if (std::hypot(s.shift_x_px, s.shift_y_px) < options_.tolerance_px) break;
  }
  x_px = x;
  y_px = y;
  return true;
}

void MarkerDetector::gaussian_fit(const PreparedFrame& frame, Detection& detection) const {
  const double radius = 0.5 * options_.marker_diameter_px;
  const int h = int(std::ceil(radius + 2.5));
  const int cx = int(std::lround(detection.x_px)), cy = int(std::lround(detection.y_px));
  if (cx - h < 0 || cy - h < 0 || cx + h >= frame.cols() || cy + h >= frame.rows()) {
    return;  // keep the centroid
  }
  const cv::Mat& c = frame.contrast(cv::Rect(cx - h, cy - h, 2 * h + 1, 2 * h + 1));
  double p[5] = {detection.x_px, detection.y_px, std::sqrt(radius * radius / 4 + 0.64), 0.0, 0.0};
  double peak = 0, edge = 0;
  int edge_count = 0;
  std::vector<double> xs, ys, values;
  for (int y = cy - h; y <= cy + h; ++y) {
    for (int x = cx - h; x <= cx + h; ++x) {
      const double v = c.at<float>(y, x);
      if (std::abs(x - cx) == h || std::abs(y - cy) == h) edge += v, ++edge_count;
      if (x == cx && y == cy) peak = v;
      xs.push_back(x);
      ys.push_back(y);
      values.push_back(v);
    }
  }
  ceres::Problem problem;
  problem.AddResidualBlock(
      new GaussianSpotResidual(std::move(xs), std::move(ys), std::move(values)), nullptr, p);
  p[4] = edge / std::max(1, edge_count);
  p[3] = peak - p[4];
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options_.max_iterations;
  solver.function_tolerance = 1e-10;
  solver.parameter_tolerance = 1e-8;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  const double moved = std::hypot(p[0] - detection.x_px, p[1] - detection.y_px);
  // Accept only a converged fit that stays on the marker; otherwise keep the centroid.
  if (summary.IsSolutionUsable() && std::isfinite(p[0]) && std::isfinite(p[1]) && p[3] > 0 &&
      moved < radius) {
    detection.x_px = p[0];
    detection.y_px = p[1];
  }
}

}  // namespace scincus::tracking
