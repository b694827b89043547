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
// 3. Candidates: local maxima over a window of the marker radius of the band-pass less its
//    surround (the contrast low-passed by 3 band-pass σ: a difference of Gaussians, in which
//    grain and shading coarser than a marker cancel) that stand above threshold_snr times that
//    image's noise SD (1.4826 · MAD over a pixel grid) and are blob-like
//    (the band-pass Hessian's eigenvalues within max_elongation of each other, which rejects the
//    ridges of thin dark structures such as a tail). For markers ≥ 4 px this search runs at half
//    resolution (a pyrDown, whose own blur is subtracted from the band-pass σ): the same matched
//    filter sampled at every second pixel, a quarter of the pixels.
// 4. Sub-pixel position, by method, at full resolution:
//    - centroid: iterative Gaussian-windowed intensity-weighted centroid of the
//      band-passed image (the fixed point is the peak of the band-pass correlated with the window);
//    - gaussian: a 2D Gaussian (x0, y0, sigma, depth, level) fitted by Ceres to the normalized
//      pixels around the centroid (the accurate option);
//    - model (default): the marker model of step 5 (plane + spot + its derivatives, linear least
//      squares; the spot marker_profile names, see MarkerProfile), moved by its own shift
//      estimate until the shift is below tolerance_px, from the candidate (the centroid where it
//      finds no spot or wanders more than a radius).
//      Its local plane makes it insensitive to a background gradient (a body edge, vignetting,
//      grain larger than a marker), which biases the centroid of the band-pass.
//    The full-resolution contrast and band-pass are computed lazily, in 16 × 16 tiles, only where
//    localization reads them (the values equal a full-frame filter's: the tile filter reads its
//    halo from the neighbouring pixels, extrapolating only at the image edge).
// 5. Marker model (score()): around a candidate, the contrast is fitted by least squares with a
//    local plane (the background the normalization left) plus a Gaussian spot of the marker's own
//    spread and its two first derivatives (which absorb a sub-pixel offset). A marker is what the
//    spot explains: likeness = E / (E + S), E the energy the spot terms explain beyond the plane,
//    S the residual energy beyond what the pixel noise accounts for (the residual sum of squares
//    less (ν + 2 √(2ν)) σ², its mean plus two SDs for pure noise with ν degrees of freedom, σ
//    the contrast's pixel noise, estimated once per frame from 4-neighbour differences). A compact
//    round dark spot of the given size on a smooth background scores near 1 at any contrast; an
//    edge, a bone border, a line's end, the letter of a label or a dark patch much larger than a
//    marker leaves most of its structure unexplained and scores low, and a bright spot scores 0.
//    significance: the spot amplitude over its standard error. detect() keeps only candidates with
//    likeness ≥ min_likeness and significance ≥ min_significance, ranked by significance ×
//    likeness.
// 6. Field of view (field_of_view.hpp): candidates outside the usable mask are dropped.
// Quality in [0, 1]: likeness · (1 − exp(−significance / 10)).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "tracking/spot_profile.hpp"

namespace scincus::tracking {

enum class LocalizationMethod { centroid, gaussian, model };
std::string_view to_string(LocalizationMethod method);
bool parse(std::string_view text, LocalizationMethod& method);

// The spot the marker model's position iterations fit (method model; docs/tracking.md compares
// them): a Gaussian of the marker's spread; the disc of an opaque bead blurred by the imaging
// chain's 0.8 px (the matched template where the image is a sharp disc); or auto (default): that
// disc with its edge blur estimated from the frames (adapt_profile(): a pooled least-squares fit
// over the first confident detections): a sharp disc on sharp beads; on beads so blurred that the
// disc has lost its flat top (fitted blur > 0.35 radii, as an image intensifier's small beads),
// the Gaussian, which the real videos favour. Until it has been estimated, auto fits the Gaussian.
enum class MarkerProfile { gaussian, disc, adaptive };
std::string_view to_string(MarkerProfile profile);  // adaptive: "auto"
bool parse(std::string_view text, MarkerProfile& profile);

struct DetectionOptions {
  double marker_diameter_px = 6.0;
  double bandpass_sigma_px = 0.0;    // 0: sqrt(R²/4 + 0.8²), the marker's own spread
  double background_sigma_px = 0.0;  // 0: 3 × diameter
  double threshold_snr = 5.0;        // candidate peaks above this many noise SDs
  double window_sigma_px = 0.0;      // centroid window; 0: 0.5 × diameter
  int max_iterations = 20;           // centroid / Gaussian-fit iterations
  double tolerance_px = 1e-3;        // centroid stops when it moves less than this
  double max_elongation = 4.0;       // candidate Hessian eigenvalue ratio (ridges above it)
  double min_likeness = 0.5;         // marker model: weakest likeness of a detection (0-1)
  double min_significance = 3.0;     // marker model: weakest spot amplitude, standard errors
  LocalizationMethod method = LocalizationMethod::model;
  MarkerProfile marker_profile = MarkerProfile::adaptive;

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
    v("min_likeness", min_likeness, "weakest marker likeness of a detection (0-1)");
    v("min_significance", min_significance, "weakest spot amplitude, standard errors");
    v("method", method, "sub-pixel localization: centroid, gaussian or model");
    v("marker_profile", marker_profile, "spot the model method fits: auto, gaussian or disc");
  }
  double effective_bandpass_sigma() const;
  double effective_background_sigma() const;
  double effective_window_sigma() const;
  double marker_sigma() const;  // SD of the Gaussian spot of the marker model, px
};

// Throws InputError naming the option when a value is out of range.
void validate(const DetectionOptions& options);

struct Detection {
  double x_px = 0.0;  // centre of the top-left pixel at (0, 0), x right, y down
  double y_px = 0.0;
  double snr = 0.0;           // band-pass peak over its noise SD
  double likeness = 0.0;      // marker model (step 5), 0-1
  double significance = 0.0;  // marker model's spot amplitude over its standard error
  float quality = 0.0f;
};

// The marker model's verdict at one position (step 5).
struct MarkerScore {
  double likeness = 0.0;
  double significance = 0.0;
  double amplitude = 0.0;                 // spot depth in contrast units (positive: dark)
  double shift_x_px = 0, shift_y_px = 0;  // spot centre relative to the position scored
  double residual = 0.0;                  // residual sum of squares of the fit, contrast²
};

// A frame after normalization and band-pass, kept so that a tracker can localize at predicted
// positions without redoing the filtering. The full-resolution images are filled lazily (tiles),
// so a PreparedFrame is not thread-safe, and it refers to the frame it was prepared from, which
// must stay unchanged while the PreparedFrame is used.
class PreparedFrame {
 public:
  int cols() const { return image_.cols; }
  int rows() const { return image_.rows; }
  double noise_sd() const { return noise_sd_; }        // of the band-pass
  double pixel_noise() const { return pixel_noise_; }  // of the contrast, per pixel
  std::size_t candidates() const { return peaks_.size(); }
  // Inside the field of view mask at the pixel nearest (x, y) (true without a mask).
  bool usable(double x_px, double y_px) const;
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
  double pixel_noise_ = 1e-3;
  cv::Mat usable_;  // CV_8U field-of-view mask (empty: the whole frame)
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

  // CV_8U, CV_16U or CV_32F, one channel. Finds the candidates (step 3); with `usable` (CV_8U,
  // the frame's size, e.g. FieldOfView::usable), only where it is non-zero.
  PreparedFrame prepare(const cv::Mat& frame, const cv::Mat& usable = {}) const;
  // For tracking near known positions (search_near, localize, score): the normalization only,
  // no candidate search (candidates() is 0, detect() finds nothing), the contrast and band-pass
  // filled lazily where they are read. The band-pass median and noise SD are taken from
  // `reference`, a recent frame of the same recording prepared in full (they follow the dose and
  // gain, which change slowly), so thresholds in noise SDs mean what they do there.
  PreparedFrame prepare_windows(const cv::Mat& frame, const cv::Mat& usable,
                                const PreparedFrame& reference) const;
  // Candidates strongest first, at most max_count (0 = all), each localized.
  std::vector<Detection> detect(const PreparedFrame& frame, int max_count = 0) const;
  std::vector<Detection> detect(const cv::Mat& frame, int max_count = 0) const {
    return detect(prepare(frame), max_count);
  }
  // The marker model at (x, y) (step 5).
  MarkerScore score(const PreparedFrame& frame, double x_px, double y_px) const;
  // Localizes starting from (x, y) (a candidate peak or a prediction).
  Detection localize(const PreparedFrame& frame, double x_px, double y_px) const;
  // The band-pass local maxima (3 × 3) within radius_px of (x, y) at full resolution that stand
  // above min_snr noise SDs, strongest first, at most max_count, each localized (tracking near a
  // known position: several, so that a neighbouring marker's peak does not hide this one's).
  std::vector<Detection> search_near(const PreparedFrame& frame, double x_px, double y_px,
                                     double radius_px, double min_snr, int max_count = 3) const;

  // marker_profile auto: adds the confident ones of `detections` (found in `frame`) to the
  // evidence on the edge blur and, once there are enough, fixes the profile to the disc with the
  // best-fitting blur; true when the profile is then fixed. Call it on the first frames until
  // needs_profile() is false (the positions found before that used the Gaussian).
  bool adapt_profile(const PreparedFrame& frame, const std::vector<Detection>& detections);
  bool needs_profile() const {
    return options_.marker_profile == MarkerProfile::adaptive && !profile_fixed_;
  }
  // The edge blur SD of the disc fitted, px (0: the Gaussian spot).
  double edge_blur_px() const {
    return position_profile_ ? position_profile_->edge_sigma_px() : 0.0;
  }
  double fitted_edge_blur_px() const { return fitted_edge_blur_px_; }  // auto: the estimate

 private:
  Detection centroid(const PreparedFrame& frame, double x_px, double y_px) const;
  void gaussian_fit(const PreparedFrame& frame, Detection& detection) const;
  bool model_fit(const PreparedFrame& frame, Detection& detection) const;  // false: kept
  // profile: the spot fitted; none: the Gaussian of marker_sigma() (scoring: how marker-like).
  MarkerScore score_once(const PreparedFrame& frame, double x_px, double y_px,
                         const SpotProfile* profile = nullptr) const;
  // The position iterations of model_fit with the given spot.
  bool fit_position(const PreparedFrame& frame, const SpotProfile* profile, double& x_px,
                    double& y_px, double* residual = nullptr) const;
  double profile_reach_px() const;  // the farthest a score window reaches, px
  // The flat-field background (step 1) from the search level (the frame or its pyrDown).
  cv::Mat estimate_background(const cv::Mat& level) const;
  // The part of prepare() and prepare_windows() both need: the frame checked, the search level
  // (the frame or one pyrDown of it, into `level`), its background and the pixel noise.
  PreparedFrame prepare_background(const cv::Mat& frame, const cv::Mat& usable,
                                   cv::Mat& level) const;

  DetectionOptions options_;
  std::optional<SpotProfile> position_profile_;  // the model's position spot (none: Gaussian)
  std::vector<double> blur_evidence_;            // auto: residual per trial edge blur, summed
  int blur_detections_ = 0;                      // auto: detections in blur_evidence_
  bool profile_fixed_ = false;                   // auto: estimated (the Gaussian, if too wide)
  double fitted_edge_blur_px_ = 0.0;
  cv::Mat bandpass_kernel_;  // full resolution
  cv::Mat search_kernel_;    // at the search scale (after the pyrDown, if any)
  cv::Mat surround_kernel_;  // the candidate image's surround, 3 band-pass σ, search scale
  int search_scale_ = 1;     // 2: candidates searched at half resolution
  int background_scale_ = 2;
};

}  // namespace scincus::tracking
