#include "tracking/marker_detection.hpp"

#include <algorithm>
#include <cmath>

#include <ceres/ceres.h>
#include <fmt/format.h>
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
  const int step = std::max(1, int(std::sqrt(double(image.total()) / 16384.0)));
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

// c = a exp(−((x−x0)² + (y−y0)²) / (2 s²)) + b on one pixel.
struct GaussianResidual {
  GaussianResidual(double x, double y, double value) : x_(x), y_(y), value_(value) {}
  template <class T>
  bool operator()(const T* p, T* residual) const {
    const T dx = T(x_) - p[0], dy = T(y_) - p[1];
    const T s2 = p[2] * p[2];
    residual[0] = p[3] * exp(-(dx * dx + dy * dy) / (T(2) * s2)) + p[4] - T(value_);
    return true;
  }
  double x_, y_, value_;
};

}  // namespace

std::string_view to_string(LocalizationMethod method) {
  return method == LocalizationMethod::gaussian ? "gaussian" : "centroid";
}

bool parse(std::string_view text, LocalizationMethod& method) {
  if (text == "centroid") {
    method = LocalizationMethod::centroid;
  } else if (text == "gaussian") {
    method = LocalizationMethod::gaussian;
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
}

MarkerDetector::MarkerDetector(const DetectionOptions& options) : options_(options) {
  validate(options_);
}

PreparedFrame MarkerDetector::prepare(const cv::Mat& frame) const {
  if (frame.empty() || frame.channels() != 1) {
    throw core::InputError("", "frame", frame.empty() ? "empty" : "several channels",
                           "one grey channel");
  }
  cv::Mat f;
  frame.convertTo(f, CV_32F);
  // Background that keeps the soft-tissue body but not the markers: a grey closing (which fills
  // dark features narrower than the structuring element) at half resolution, then smoothed.
  const double d = options_.marker_diameter_px;
  cv::Mat half;
  cv::resize(f, half, cv::Size((f.cols + 1) / 2, (f.rows + 1) / 2), 0, 0, cv::INTER_AREA);
  const int k = 2 * int(std::ceil(0.5 * (0.5 * d + 1.5))) + 1;  // odd, > marker at half scale
  const cv::Mat element = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k));
  cv::morphologyEx(half, half, cv::MORPH_CLOSE, element);
  const double smooth = 0.25 * options_.effective_background_sigma();
  cv::GaussianBlur(half, half, cv::Size(), smooth);
  cv::Mat background;
  cv::resize(half, background, f.size(), 0, 0, cv::INTER_LINEAR);

  PreparedFrame prepared;
  cv::Mat& c = prepared.contrast;
  c.create(f.size(), CV_32F);
  for (int y = 0; y < f.rows; ++y) {
    const auto* fi = f.ptr<float>(y);
    const auto* bi = background.ptr<float>(y);
    auto* ci = c.ptr<float>(y);
    for (int x = 0; x < f.cols; ++x) ci[x] = bi[x] > 0 ? 1.0f - fi[x] / bi[x] : 0.0f;
  }
  cv::GaussianBlur(c, prepared.bandpass, cv::Size(), options_.effective_bandpass_sigma());
  double median = 0, sd = 1;
  robust_level(prepared.bandpass, median, sd);
  prepared.bandpass -= median;
  prepared.noise_sd = sd;
  return prepared;
}

std::vector<Detection> MarkerDetector::detect(const PreparedFrame& frame, int max_count) const {
  const cv::Mat& bp = frame.bandpass;
  const float threshold = float(options_.threshold_snr * frame.noise_sd);
  const int r = std::max(1, int(std::lround(0.5 * options_.marker_diameter_px)));
  struct Peak {
    float value;
    int x, y;
  };
  std::vector<Peak> peaks;
  for (int y = 0; y < bp.rows; ++y) {
    const auto* row = bp.ptr<float>(y);
    for (int x = 0; x < bp.cols; ++x) {
      const float v = row[x];
      if (v <= threshold) continue;
      bool is_max = true;
      for (int yy = std::max(0, y - r); yy <= std::min(bp.rows - 1, y + r) && is_max; ++yy) {
        const auto* other = bp.ptr<float>(yy);
        for (int xx = std::max(0, x - r); xx <= std::min(bp.cols - 1, x + r); ++xx) {
          // Ties go to the first in raster order, so a flat top yields one peak.
          const bool before = yy < y || (yy == y && xx < x);
          if (other[xx] > v || (before && other[xx] == v)) {
            is_max = false;
            break;
          }
        }
      }
      if (is_max) peaks.push_back({v, x, y});
    }
  }
  std::sort(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) {
    return a.value != b.value ? a.value > b.value : (a.y != b.y ? a.y < b.y : a.x < b.x);
  });
  if (max_count > 0 && int(peaks.size()) > max_count) peaks.resize(std::size_t(max_count));
  std::vector<Detection> detections;
  detections.reserve(peaks.size());
  for (const auto& peak : peaks) {
    Detection detection = localize(frame, peak.x, peak.y);
    detection.snr = peak.value / frame.noise_sd;
    detection.quality = float(1.0 - std::exp(-detection.snr / 10.0));
    detections.push_back(detection);
  }
  return detections;
}

Detection MarkerDetector::localize(const PreparedFrame& frame, double x_px, double y_px) const {
  Detection detection = centroid(frame, x_px, y_px);
  if (options_.method == LocalizationMethod::gaussian) gaussian_fit(frame, detection);
  const int xi = std::clamp(int(std::lround(detection.x_px)), 0, frame.bandpass.cols - 1);
  const int yi = std::clamp(int(std::lround(detection.y_px)), 0, frame.bandpass.rows - 1);
  detection.snr = frame.bandpass.at<float>(yi, xi) / frame.noise_sd;
  detection.quality = float(1.0 - std::exp(-std::max(0.0, detection.snr) / 10.0));
  return detection;
}

Detection MarkerDetector::centroid(const PreparedFrame& frame, double x_px, double y_px) const {
  // Iterative Gaussian-windowed centroid: x ← Σ w_i b_i x_i / Σ w_i b_i with the window w centred
  // on the current estimate. Its fixed point is a stationary point of the band-pass correlated
  // with the window, which for a symmetric marker is its centre (no pixel-locking, unlike a hard
  // circular mask).
  const cv::Mat& bp = frame.bandpass;
  const double sw = options_.effective_window_sigma();
  const double inv2 = 1.0 / (2 * sw * sw);
  const int h = int(std::ceil(2.5 * sw));
  double x = x_px, y = y_px;
  for (int it = 0; it < options_.max_iterations; ++it) {
    const int cx = int(std::lround(x)), cy = int(std::lround(y));
    double sum = 0, sx = 0, sy = 0;
    for (int yy = std::max(0, cy - h); yy <= std::min(bp.rows - 1, cy + h); ++yy) {
      const auto* row = bp.ptr<float>(yy);
      const double dy = yy - y;
      for (int xx = std::max(0, cx - h); xx <= std::min(bp.cols - 1, cx + h); ++xx) {
        const double dx = xx - x;
        const double w = std::exp(-(dx * dx + dy * dy) * inv2) * row[xx];
        sum += w, sx += w * dx, sy += w * dy;
      }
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

void MarkerDetector::gaussian_fit(const PreparedFrame& frame, Detection& detection) const {
  const cv::Mat& c = frame.contrast;
  const double radius = 0.5 * options_.marker_diameter_px;
  const int h = int(std::ceil(radius + 2.5));
  const int cx = int(std::lround(detection.x_px)), cy = int(std::lround(detection.y_px));
  if (cx - h < 0 || cy - h < 0 || cx + h >= c.cols || cy + h >= c.rows) return;  // keep centroid
  double p[5] = {detection.x_px, detection.y_px, std::sqrt(radius * radius / 4 + 0.64), 0.0, 0.0};
  double peak = 0, edge = 0;
  int edge_count = 0;
  ceres::Problem::Options problem_options;
  problem_options.enable_fast_removal = false;
  ceres::Problem problem(problem_options);
  for (int y = cy - h; y <= cy + h; ++y) {
    for (int x = cx - h; x <= cx + h; ++x) {
      const double v = c.at<float>(y, x);
      if (std::abs(x - cx) == h || std::abs(y - cy) == h) edge += v, ++edge_count;
      if (x == cx && y == cy) peak = v;
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<GaussianResidual, 1, 5>(new GaussianResidual(x, y, v)),
          nullptr, p);
    }
  }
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
