#pragma once
// Marker detection and sub-pixel localization in one x-ray frame.
//
// 1. Flat-field normalization: the frame is divided by its background (a wide Gaussian of the
//    frame, computed at quarter resolution), so contrast c = 1 − I / background is independent of
//    the intensifier's vignetting and of the dose; markers (dark) are positive.
// 2. Band-pass matched to the marker: c low-passed by a Gaussian of bandpass_sigma_px (default from
//    the diameter), the large scales already removed by step 1.
// 3. Candidates: local maxima over a window of the marker radius that stand above threshold_snr
//    times the band-passed image's noise SD (1.4826 · MAD over a pixel grid).
// 4. Sub-pixel position, by method:
//    - centroid (default): iterative Gaussian-windowed intensity-weighted centroid of the
//      band-passed image (the fixed point is the peak of the band-pass correlated with the window);
//    - gaussian: a 2D Gaussian (x0, y0, sigma, depth, level) fitted by Ceres to the normalized
//    pixels
//      around the centroid (the accurate option).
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
// positions without redoing the filtering.
struct PreparedFrame {
  cv::Mat contrast;       // CV_32F, 1 − I / background
  cv::Mat bandpass;       // CV_32F
  double noise_sd = 0.0;  // of bandpass
};

class MarkerDetector {
 public:
  explicit MarkerDetector(const DetectionOptions& options);
  const DetectionOptions& options() const { return options_; }

  PreparedFrame prepare(const cv::Mat& frame) const;  // CV_8U, CV_16U or CV_32F, one channel
  // Candidates strongest first, at most max_count (0 = all), each localized.
  std::vector<Detection> detect(const PreparedFrame& frame, int max_count = 0) const;
  std::vector<Detection> detect(const cv::Mat& frame, int max_count = 0) const {
    return detect(prepare(frame), max_count);
  }
  // Localizes starting from (x, y) (a candidate peak or a prediction).
  Detection localize(const PreparedFrame& frame, double x_px, double y_px) const;

 private:
  Detection centroid(const PreparedFrame& frame, double x_px, double y_px) const;
  void gaussian_fit(const PreparedFrame& frame, Detection& detection) const;

  DetectionOptions options_;
  cv::Mat bandpass_kernel_;
};

}  // namespace scincus::tracking
