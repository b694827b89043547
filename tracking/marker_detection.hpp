#pragma once
// Marker detection and sub-pixel localization in one x-ray frame.
//
// 1. Flat-field normalization: the frame is divided by its background, so contrast
//    c = 1 − I / background is independent of the intensifier's vignetting and of the dose;
//    markers (dark) are positive. The background (a grey closing, which fills dark features
//    narrower than the marker, then a wide Gaussian) is computed on the frame reduced by an image
//    pyramid to about one marker diameter per pixel, and interpolated bilinearly.
// 2. Band-pass matched to the marker: c low-passed by a Gaussian of bandpass_sigma_px (default from
//    the diameter), the large scales already removed by step 1.
// 3. Candidates: local maxima over a window of the marker radius that stand above threshold_snr
//    times the band-passed image's noise SD (1.4826 · MAD over a pixel grid) and are blob-like
//    (the band-pass Hessian's eigenvalues within max_elongation of each other, which rejects the
//    ridges of thin dark structures such as a tail). For markers ≥ 4 px this search runs at half
//    resolution (a pyrDown, whose own blur is subtracted from the band-pass σ): the same matched
//    filter sampled at every second pixel, a quarter of the pixels.
// 4. Sub-pixel position, by method, at full resolution:
//    - centroid (default): iterative Gaussian-windowed intensity-weighted centroid of the
//      band-passed image (the fixed point is the peak of the band-pass correlated with the window);
//    - gaussian: a 2D Gaussian (x0, y0, sigma, depth, level) fitted by Ceres to the normalized
//      pixels around the centroid (the accurate option).
//    The full-resolution contrast and band-pass are computed lazily, in 16 × 16 tiles, only where
//    localization reads them (the values equal a full-frame filter's: the tile filter reads its
//    halo from the neighbouring pixels, extrapolating only at the image edge).
// Quality in [0, 1]: 1 − exp(−snr / 10) on the band-pass peak's signal-to-noise ratio.
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

namespace scincus::tracking {

enum class LocalizationMethod { centroid, gaussian };
std::string_view to_string(LocalizationMethod method);
bool parse(std::string_view text, LocalizationMethod& method);

struct DetectionOptions {
  double marker_diameter_px = 6.0;
  double bandpass_sigma_px = 0.0;    // 0: sqrt(R²/4 + 0.8²), the marker's own spread
  double background_sigma_px = 0.0;  // 0: 3 × diameter
  double threshold_snr = 5.0;        // candidate peaks above this many noise SDs
  double window_sigma_px = 0.0;      // centroid window; 0: 0.5 × diameter
  int max_iterations = 20;           // centroid / Gaussian-fit iterations
  double tolerance_px = 1e-3;        // centroid stops when it moves less than this
  double max_elongation = 4.0;       // candidate Hessian eigenvalue ratio (ridges above it)
  LocalizationMethod method = LocalizationMethod::centroid;

  template <class V>
  void visit(V& v) {
    v("marker_diameter_px", marker_diameter_px, "marker diameter, px");
    v("bandpass_sigma_px", bandpass_sigma_px, "band-pass Gaussian SD, px (0 = from the diameter)");
    v("background_sigma_px", background_sigma_px, "background Gaussian SD, px (0 = 3 diameters)");
    v("threshold_snr", threshold_snr, "candidate threshold, noise SDs of the band-passed image");
    v("window_sigma_px", window_sigma_px, "centroid window SD, px (0 = half the diameter)");
    v("max_iterations", max_iterations, "localization iterations");
    v("tolerance_px", tolerance_px, "centroid convergence, px");
    v("max_elongation", max_elongation, "largest Hessian eigenvalue ratio of a candidate");
    v("method", method, "sub-pixel localization: centroid or gaussian");
  }
  double effective_bandpass_sigma() const;
  double effective_background_sigma() const;
  double effective_window_sigma() const;
};

// Throws InputError naming the option when a value is out of range.
void validate(const DetectionOptions& options);

struct Detection {
  double x_px = 0.0;  // centre of the top-left pixel at (0, 0), x right, y down
  double y_px = 0.0;
  double snr = 0.0;  // band-pass peak over its noise SD
  float quality = 0.0f;
};

// A frame after normalization and band-pass, kept so that a tracker can localize at predicted
// positions without redoing the filtering. The full-resolution images are filled lazily (tiles),
// so a PreparedFrame is not thread-safe, and it refers to the frame it was prepared from, which
// must stay unchanged while the PreparedFrame is used.
class PreparedFrame {
 public:
  int cols() const { return image_.cols; }
  int rows() const { return image_.rows; }
  double noise_sd() const { return noise_sd_; }  // of the band-pass
  // The band-pass (CV_32F, median removed) and the contrast (CV_32F, 1 − I / background), valid
  // inside `rect` (clipped to the frame) after the call.
  const cv::Mat& bandpass(cv::Rect rect) const;
  const cv::Mat& contrast(cv::Rect rect) const;

 private:
  friend class MarkerDetector;
  static constexpr int kTile = 16;
  void ensure(std::vector<unsigned char>& done, cv::Rect rect, bool bandpass) const;
  void fill_contrast(cv::Rect rect) const;

  cv::Mat image_;                                               // the frame, one channel
  cv::Mat background_;                                          // CV_32F, at 1 / background_scale_
  double background_scale_x_ = 1.0, background_scale_y_ = 1.0;  // frame px per background px
  cv::Mat kernel_;                                              // band-pass kernel, CV_32F column
  double median_ = 0.0;                                         // of the band-pass, removed
  double noise_sd_ = 1.0;
  int tiles_x_ = 0, tiles_y_ = 0;
  mutable cv::Mat contrast_, bandpass_;
  mutable std::vector<unsigned char> contrast_done_, bandpass_done_;
  struct Peak {
    float value;
    int x, y;  // full-resolution pixel
  };
  std::vector<Peak> peaks_;  // candidates, strongest first
};

class MarkerDetector {
 public:
  explicit MarkerDetector(const DetectionOptions& options);
  const DetectionOptions& options() const { return options_; }

  // CV_8U, CV_16U or CV_32F, one channel. Finds the candidates (step 3).
  PreparedFrame prepare(const cv::Mat& frame) const;
  // Candidates strongest first, at most max_count (0 = all), each localized.
  std::vector<Detection> detect(const PreparedFrame& frame, int max_count = 0) const;
  std::vector<Detection> detect(const cv::Mat& frame, int max_count = 0) const {
    return detect(prepare(frame), max_count);
  }
  // Localizes starting from (x, y) (a candidate peak or a prediction).
  Detection localize(const PreparedFrame& frame, double x_px, double y_px) const;
  // The band-pass local maxima (3 × 3) within radius_px of (x, y) at full resolution that stand
  // above min_snr noise SDs, strongest first, at most max_count, each localized (tracking near a
  // known position: several, so that a neighbouring marker's peak does not hide this one's).
  std::vector<Detection> search_near(const PreparedFrame& frame, double x_px, double y_px,
                                     double radius_px, double min_snr, int max_count = 3) const;

 private:
  Detection centroid(const PreparedFrame& frame, double x_px, double y_px) const;
  void gaussian_fit(const PreparedFrame& frame, Detection& detection) const;

  DetectionOptions options_;
  cv::Mat bandpass_kernel_;  // full resolution
  cv::Mat search_kernel_;    // at the search scale (after the pyrDown, if any)
  int search_scale_ = 1;     // 2: candidates searched at half resolution
  int background_scale_ = 2;
};

}  // namespace scincus::tracking
