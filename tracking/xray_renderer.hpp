#pragma once
// Synthetic dorsal-view x-ray video of a sand-swimming lizard with lead markers on its midline,
// deterministic from a seed, with its ground truth. It serves tests, benchmarks and sample_data/.
//
// Image model (grey levels in DN of an 8-bit camera behind an image intensifier):
//   mu(p) = background_dn · V(p) · (1 + T(p)) · (1 − body_contrast · B(p)) · (1 − c_m · Σ_j D_j(p))
// V: vignetting of the intensifier field, 1 − vignetting · (r / r_corner)²; T: static grain texture
// (Gaussian-filtered white noise, relative rms texture_contrast); B: the soft-tissue body, a
// tapered band around the midline with blurred edges; D_j: marker j, a disc of the given diameter
// blurred by a Gaussian of blur_sigma_px and integrated over the pixel (marker_profile()). Noise:
// Poisson photon noise (Gaussian approximation, variance gain · mu, photons_per_pixel at the
// background level) plus read noise, then rounding to 8 bits. The marker depth c_m is set so that
// the marker's contrast c_m · level over the noise SD at that level equals `cnr` on the body at the
// image centre. Geometry: the midline follows core::BodyWave (snout s = 0), moving forward (+x lab,
// image right) at v_x = eta · v_w; lab y is image up. Optional barrel distortion moves every image
// point p to c + (p − c)(1 − distortion · |p − c|² / r_corner²); the truth in pixels is the
// distorted position.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/body_wave.hpp"
#include "core/matrix.hpp"

namespace scincus::tracking {

struct XraySynthOptions {
  int seed = 1;
  int frames = 500;
  double fps = 250.0;
  int width = 512;
  int height = 512;
  int markers = 10;
  double marker_diameter_px = 6.0;
  double a_over_lambda = 0.2;  // docs/REFERENCE.md §1: 0.20 ± 0.04
  double xi = 1.0;             // waves on the body (single-period wave)
  double f_hz = 2.5;
  double eta = 0.5;               // docs/REFERENCE.md §1: η ≈ 0.5
  double cnr = 5.0;               // marker contrast over noise SD
  double distortion = 0.0;        // barrel coefficient at the image corner (0 = none)
  double body_length_mm = 100.0;  // docs/REFERENCE.md §1: ≈ 10 cm
  double px_per_mm = 0.0;         // 0: chosen so the whole path stays in view
  double first_marker_s = 0.05;   // marker 0 at this fraction of L from the snout
  double last_marker_s = 0.90;    // last marker at this fraction of L
  double blur_sigma_px = 0.8;
  double background_dn = 160.0;
  double photons_per_pixel = 500.0;
  double read_noise_dn = 4.0;
  double body_contrast = 0.15;  // fraction of the flux the soft tissue absorbs on the midline
  double body_width_mm = 14.0;
  double texture_contrast = 0.02;
  double texture_scale_px = 8.0;
  double vignetting = 0.25;
  double phase_s = 0.0;  // time of frame 0 on the wave's clock

  template <class V>
  void visit(V& v) {
    v("seed", seed, "random seed; the same seed gives the same video");
    v("frames", frames, "number of frames");
    v("fps", fps, "frame rate, frames/s");
    v("width", width, "image width, px");
    v("height", height, "image height, px");
    v("markers", markers, "lead markers on the midline");
    v("marker_diameter_px", marker_diameter_px, "marker disc diameter, px");
    v("a_over_lambda", a_over_lambda, "wave amplitude over wavelength");
    v("xi", xi, "number of waves on the body");
    v("f_hz", f_hz, "undulation frequency, Hz");
    v("eta", eta, "wave efficiency v_x / v_w");
    v("cnr", cnr, "marker contrast-to-noise ratio at the image centre");
    v("distortion", distortion, "barrel distortion at the image corner");
    v("body_length_mm", body_length_mm, "body length L, mm");
    v("px_per_mm", px_per_mm, "image scale, px/mm (0 = fit the path to the image)");
    v("first_marker_s", first_marker_s, "first marker position, fraction of L");
    v("last_marker_s", last_marker_s, "last marker position, fraction of L");
    v("blur_sigma_px", blur_sigma_px, "Gaussian blur of the imaging chain, px");
    v("background_dn", background_dn, "background level at the centre, DN");
    v("photons_per_pixel", photons_per_pixel, "detected photons per pixel at the background level");
    v("read_noise_dn", read_noise_dn, "read noise SD, DN");
    v("body_contrast", body_contrast, "fraction of the flux absorbed by the body");
    v("body_width_mm", body_width_mm, "body width, mm");
    v("texture_contrast", texture_contrast, "relative rms of the grain texture");
    v("texture_scale_px", texture_scale_px, "correlation length of the grain texture, px");
    v("vignetting", vignetting, "relative fall-off of the intensifier field at the corner");
    v("phase_s", phase_s, "wave clock at frame 0, s");
  }
};

// Throws InputError naming the option (as its command-line flag) when a value is out of range, or
// when the run would not fit in memory (require_memory).
void validate(const XraySynthOptions& options);
// The memory a rendering holds (per-frame scenes and truth, one frame's images), estimated before
// any of it is allocated: InputError naming --frames (or --size when the image dominates), the
// estimate and the limit (core/memory_budget.hpp, --max-memory) when it does not fit.
void require_memory(const XraySynthOptions& options);

// One frame's content in image pixels (after distortion).
struct XrayScene {
  std::vector<Eigen::Vector2d> markers_px;
  std::vector<Eigen::Vector2d> midline_px;  // snout to tail, densely sampled
  std::vector<double> body_half_width_px;   // at each midline point
};

// A blurred disc of radius_px centred at the origin, averaged over the pixel centred at (dx, dy)
// (4 × 4 sub-samples; radial edge profile Φ((R − d)/σ), whose integral is π (R² + σ²)). 1 inside,
// 0 far outside. The benchmark's
// Cramér–Rao bound uses this same function.
double marker_profile(double dx, double dy, double radius_px, double blur_sigma_px);

// The fixed part of the imaging chain: texture, vignetting, noise model.
class XrayImager {
 public:
  explicit XrayImager(const XraySynthOptions& options);
  // Renders a frame (CV_8U). The noise of frame `index` depends only on the seed and the index.
  cv::Mat render(const XrayScene& scene, int index, bool noise = true) const;
  // Expected grey level (before noise and rounding) for a scene: CV_32F.
  cv::Mat expected(const XrayScene& scene) const;

  double marker_depth() const { return marker_depth_; }  // c_m
  double gain_dn_per_photon() const { return gain_; }
  double noise_sd_dn(double level_dn) const;  // photon + read noise at a level

 private:
  XraySynthOptions options_;
  cv::Mat flat_;  // background_dn · V · (1 + T), CV_32F
  double marker_depth_ = 0.0;
  double gain_ = 0.0;
};

// A whole synthetic trial: scene per frame and the ground truth.
struct XraySynthesis {
  explicit XraySynthesis(const core::BodyWave& body_wave) : wave(body_wave) {}
  core::BodyWave wave;
  double px_per_mm = 0.0;
  double v_x_m_s = 0.0;
  std::vector<double> marker_s_m;          // arc position of each marker from the snout
  core::RowMatrix truth_x_px, truth_y_px;  // frames × markers, image pixels (distorted)
  core::RowMatrix truth_x_m, truth_y_m;    // frames × markers, lab frame (m)
  Eigen::Vector2d origin_px;               // image position of the lab origin (undistorted)
  std::vector<XrayScene> scenes;           // one per frame
};

XraySynthesis plan_xray(const XraySynthOptions& options);

// Renders the trial and writes DIR/xray.avi (FFV1, lossless, 8-bit grey), DIR/trial.h5 (/meta,
// /xray, /truth) and DIR/truth.json. DIR follows the output-folder rule (core::AtomicDirectory):
// new, empty or written by scincus (it holds a .scincus-manifest), never a folder of the user's;
// the files are staged beside it and put in place together. Returns the plan.
XraySynthesis write_synthetic_xray(const std::filesystem::path& directory,
                                   const XraySynthOptions& options);
// The same files written into an existing folder as it is, with no output-folder rule: for a
// caller that stages them in its own core::AtomicDirectory (synth trial adds EMG to them).
XraySynthesis render_synthetic_xray(const std::filesystem::path& folder,
                                    const XraySynthOptions& options);

}  // namespace scincus::tracking
