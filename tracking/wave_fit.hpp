#pragma once
// Travelling-wave fit of marker tracks (docs/DESIGN.md §6 "What is hard": tracking).
//
//   1. Heading and forward speed from the markers' mean motion (a straight-line fit of the marker
//      centroid over time); v_x is that speed.
//   2. Coordinates rotated and translated into a frame travelling with the animal: X forward along
//      the heading, Y to the animal's left. (Fitting in the lab frame would measure v_w − v_x.)
//   3. Initial f from the FFT (FFTW) of the markers' lateral motion, initial λ from the slope of
//      the lateral motion's phase at f along the body, initial A from its RMS.
//   4. One Ceres fit over all markers and frames, with a robust loss, of
//          Y = A sin(2π (X/λ + f t) + φ) + c_t
//      (c_t an optional per-frame lateral offset: recoil of the body as a whole, eliminated inside
//      each frame's cost by variable projection, so Ceres solves for A, λ, f, φ only). The wave
//      speed is v_w = λ f and η = v_x / v_w.
//   5. Standard errors from (JᵀJ)⁻¹ of the (projected) Jacobian — the marginal covariance of the
//      wave parameters, c_t eliminated by the Schur complement — scaled by the residual variance;
//      R² overall and per frame.
//
// Refusals (core::SolveError, naming the quantity): fewer than min_cycles cycles of data (f is not
// determined), less than min_wavelength_fraction of a wavelength spanned by the markers (λ is not
// determined), f at or above max_nyquist_fraction of the Nyquist frequency, too few markers or
// frames. A fit that runs but does not converge, or converges to a poor fit (R² < min_r2), is
// reported through WaveFit::termination and its message, never silently.
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/hdf5_file.hpp"
#include "core/marker_tracks.hpp"
#include "core/termination.hpp"
#include "core/wave.hpp"

namespace scincus::tracking {

enum class RobustLoss { none, huber, cauchy };
std::string_view to_string(RobustLoss loss);
bool parse(std::string_view text, RobustLoss& loss);

struct WaveFitOptions {
  double start_s = 0.0;  // time window on the trial clock (inclusive)
  double end_s = 1e300;  // (inclusive); the default takes every frame
  RobustLoss loss = RobustLoss::huber;
  // Robust loss scale in units of the residual noise σ, which is estimated from the data (MAD of
  // the residuals at the initial guess, then re-estimated once after the first solve).
  double loss_scale_sigma = 3.0;
  bool per_frame_offset = true;      // fit a lateral offset c_t per frame (body recoil)
  double function_tolerance = 1e-6;  // Ceres: relative cost change that stops the solve (its
                                     // default; docs/tracking.md: tighter buys no accuracy)
  double parameter_tolerance = 1e-8;
  int max_iterations = 100;
  double min_cycles = 2.0;                     // refuse when duration · f is below this
  double min_wavelength_fraction = 1.0 / 3.0;  // refuse when the body spans less than this of λ
  double max_nyquist_fraction = 0.95;          // refuse when f is above this fraction of fps/2
  double min_r2 = 0.5;                         // below: termination poor_fit
  int min_markers = 3;
  // Initial guesses that override the FFT / phase-slope estimates (NaN: estimate from the data).
  double initial_f_hz = std::numeric_limits<double>::quiet_NaN();
  double initial_lambda_m = std::numeric_limits<double>::quiet_NaN();
  bool standard_errors = true;  // compute the covariance of A, λ, f, φ

  template <class V>
  void visit(V& v) {
    v("start_s", start_s, "first time used, s (trial clock)");
    v("end_s", end_s, "last time used, s (trial clock)");
    v("loss", loss, "robust loss: none, huber or cauchy");
    v("loss_scale_sigma", loss_scale_sigma, "robust loss scale in units of the residual noise");
    v("per_frame_offset", per_frame_offset, "fit a lateral offset per frame (recoil)");
    v("function_tolerance", function_tolerance, "Ceres relative cost-change tolerance");
    v("parameter_tolerance", parameter_tolerance, "Ceres relative step tolerance");
    v("max_iterations", max_iterations, "Ceres iteration limit");
    v("min_cycles", min_cycles, "refuse below this many cycles of data");
    v("min_wavelength_fraction", min_wavelength_fraction,
      "refuse when the markers span less than this fraction of a wavelength");
    v("max_nyquist_fraction", max_nyquist_fraction, "refuse when f exceeds this fraction of fps/2");
    v("min_r2", min_r2, "R^2 below which the fit is reported as poor");
    v("min_markers", min_markers, "fewest markers with data");
    v("initial_f_hz", initial_f_hz, "initial f (NaN: from the FFT)");
    v("initial_lambda_m", initial_lambda_m, "initial wavelength (NaN: from the phase slope)");
    v("standard_errors", standard_errors,
      "compute standard errors (covariance of the wave parameters)");
  }
  // Throws core::InputError naming the field, the value and the rule.
  void validate() const;
};

struct WaveFit {
  // converged, not_converged or poor_fit (core/termination.hpp).
  using Termination = core::Termination;
  Termination termination = Termination::not_converged;
  std::string message;  // never empty

  core::WaveParameters wave;         // SI; se NaN where the covariance could not be computed
  double phase_rad = 0.0;            // φ of the co-moving-frame model
  double heading_rad = 0.0;          // direction of travel in the lab frame, to +x
  std::vector<double> r2_per_frame;  // NaN for frames with fewer than 3 markers
  std::vector<double> times_s;       // time of each frame used
  double residual_rms_m = 0.0;       // of the inlying residuals
  double noise_sigma_m = 0.0;        // robust (MAD) noise estimate
  int observations = 0;
  int iterations = 0;
  bool standard_errors_ok = false;  // false: every se is NaN, message says why

  // The initial guesses, for inspection.
  double initial_f_hz = 0.0;
  double initial_lambda_m = 0.0;
  double initial_amplitude_m = 0.0;

  double guess_s = 0.0, solve_s = 0.0, covariance_s = 0.0;  // timings
  bool ok() const { return termination == Termination::converged; }
};

// Fits the travelling wave to lab-frame tracks (marker 0 the most snout-ward). Throws
// core::SolveError when the data cannot determine a parameter, core::InputError for bad options.
// source names the input in error messages (a file path; may be empty).
WaveFit fit_wave(const core::MarkerTracks& tracks, const WaveFitOptions& options = {},
                 const std::string& source = "");

// Writes /kinematics (attributes per docs/DESIGN.md §4 plus per-frame R²) and the fit settings.
void write_wave_fit(core::Hdf5File& file, const WaveFit& fit, const WaveFitOptions& options);

}  // namespace scincus::tracking
