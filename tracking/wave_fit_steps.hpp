#pragma once
// The steps of tracking::fit_wave, one function each, in the order tracking/wave_fit.hpp lists
// them, and the state they hand on to each other. Internal to the wave fit: only wave_fit.cpp
// includes this header.
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "core/marker_tracks.hpp"
#include "tracking/wave_fit.hpp"
#include "tracking/wave_residual.hpp"

namespace scincus::tracking::wave_fit_steps {

// The frames in the time window and the markers with data in it.
struct Window {
  std::vector<int> frames;      // track frame indices in the window
  std::vector<int> markers;     // track marker indices used
  std::vector<double> times_s;  // trial-clock time of each window frame
  double t_mid = 0.0;
  double duration_s = 0.0;
  double fps = 0.0;
};

// A velocity component and its standard error.
struct Velocity {
  double v = 0.0, se = std::numeric_limits<double>::quiet_NaN();
};
struct MeanMotion {
  Velocity x, y;
};

// Per-marker time series in lab coordinates (present samples only; t relative to the window's
// middle), their centroid, and the body axis from the most tailward to the most snoutward marker.
struct LabSeries {
  std::vector<std::vector<double>> t_of, x_of, y_of;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  Eigen::Vector2d body_axis = Eigen::Vector2d::Zero();  // unit vector
  double body_span = 0.0;                               // distance tail to head, m
};

// Step 1's result: the lab-frame mean motion and the direction of travel.
struct Travel {
  MeanMotion motion;
  double heading_rad = 0.0;
};

// One observation: marker m in frame i (index into the window), co-moving coordinates.
struct Observation {
  int frame;    // index into the window
  int marker;   // index into the used markers
  double t;     // time relative to the window's middle, s
  double X, Y;  // co-moving frame: forward, left (m)
};

// Step 3's result: the initial guess of the wave, from the spectrum and the phase slope.
struct InitialGuess {
  double f_hz = 0.0;         // signed: negative for a wave that runs snoutward
  double lambda_m = 0.0;     // > 0
  double amplitude_m = 0.0;  // from the RMS of the lateral motion
  double direction = 1.0;    // −1 for a wave that runs snoutward (phase slope < 0)
  double intercept = 0.0;    // of the phase against the forward position, rad
  double x_span_m = 0.0;     // forward span of the markers' mean positions
};

// The model Y = A sin(2π (X/λ + f t) + φ) + c_t: the parameters Ceres solves for and the
// per-frame offsets (all 0 without per-frame offsets).
struct WaveModel {
  double parameters[4] = {0.0, 0.0, 0.0, 0.0};  // A, λ, f, φ
  std::vector<double> offsets;                  // c_t per window frame
};

// Step 4's Ceres problem, kept alive for step 5 (its frame costs give the Jacobian).
struct CeresFit {
  CeresFit(const WaveFitOptions& options, double noise_sigma);
  ceres::Problem problem;
  double sigma;  // noise estimate the loss scale is set from
  ceres::LossFunctionWrapper loss;
  // The frames' cost functions (owned by the problem), for the covariance; with per-frame
  // offsets, each frame's offset is eliminated inside its cost (variable projection), so Ceres
  // solves for the 4 wave parameters only.
  std::vector<const ceres::CostFunction*> frame_costs;
  std::vector<std::pair<const ProjectedFrameWaveResidual*, int>> projected;
  ceres::Solver::Summary summary;
  int iterations = 0;
  bool usable = false;
  std::vector<double> residuals;  // at the solution, in observation order
};

// Step 5's result.
struct StandardErrors {
  Eigen::Matrix4d covariance;  // of A, λ, f, φ; NaN unless ok
  bool ok = false;
  std::string note;  // why there are none (empty when ok)
};

// Before step 1: the frames in the time window and the markers with at least 8 points in it.
Window select_window(const core::MarkerTracks& tracks, const WaveFitOptions& options,
                     const std::string& source);

// Step 1 (input): the markers' lab-frame series and the body axis.
LabSeries lab_series(const core::MarkerTracks& tracks, const Window& w, const std::string& source);
// Step 1: heading and forward speed from the markers' mean motion, with the wobble at the
// harmonics of f_hz removed (0: straight lines).
Travel heading_and_speed(const LabSeries& lab, const Window& w, double f_hz);

// Step 2: co-moving coordinates of every observation for the heading and speed of `travel`.
std::vector<Observation> co_moving(const core::MarkerTracks& tracks, const Window& w,
                                   const LabSeries& lab, const Travel& travel);

// Step 3: initial f from the FFT of the lateral motion (or options.initial_f_hz).
double initial_frequency(const std::vector<Observation>& observations, const Window& w,
                         const WaveFitOptions& options, const std::string& source);
// Step 3: refuses an initial f the window cannot determine (too few cycles, near Nyquist).
void refuse_undetermined_frequency(double f0, const Window& w, const WaveFitOptions& options,
                                   const std::string& source);
// Step 3: initial λ from the phase slope along the body, initial A from the RMS, the direction.
InitialGuess initial_wavelength_and_amplitude(const std::vector<Observation>& observations,
                                              const Window& w, double f0,
                                              const WaveFitOptions& options,
                                              const std::string& source);

// Step 4 (start): the model at the initial guess, the forward coordinate centred, A, φ and the
// offsets at their linear least-squares values.
WaveModel start_model(const InitialGuess& guess, std::vector<Observation>& observations,
                      const WaveFitOptions& options, std::size_t n_frames);
// Step 4 (start): the robust noise σ at the starting model, which sets the loss scale.
double noise_sigma_at_start(const std::vector<Observation>& observations, const WaveModel& model,
                            const WaveFitOptions& options, double amplitude0);
// Step 4: one residual block per frame.
void add_frame_residuals(CeresFit& ceres_fit, const std::vector<Observation>& observations,
                         WaveModel& model, const WaveFitOptions& options);
// Step 4: the Ceres solve, polished once with the noise re-estimated at the solution.
void solve(CeresFit& ceres_fit, WaveModel& model, const std::vector<Observation>& observations,
           const WaveFitOptions& options);
// Step 4 (end): canonical signs, A > 0 and λ > 0, and φ in [−π, π].
void canonicalize_signs(WaveModel& model);
// Step 4 (end): refuses a fitted f or λ the data cannot determine.
void refuse_undetermined_fit(const WaveModel& model, bool usable, const Window& w,
                             const InitialGuess& guess, const WaveFitOptions& options,
                             const std::string& source);

// Step 5: R² per frame into fit.r2_per_frame, the noise σ and inlying RMS into fit; returns the
// overall R².
double goodness_of_fit(const std::vector<Observation>& observations,
                       const std::vector<double>& residuals, const WaveFitOptions& options,
                       std::size_t n_frames, WaveFit& fit);
// Step 5: covariance of the wave parameters from (JᵀJ)⁻¹, scaled by the residual variance.
StandardErrors standard_errors(const CeresFit& ceres_fit, const WaveModel& model,
                               const WaveFitOptions& options, int observations, int frames);
// Steps 4 and 5: the wave parameters, v_w = λ f, v_x (step 1 again with the fitted f) and
// η = v_x / v_w, with their standard errors by the delta method, into fit.wave.
void derive_wave_parameters(const LabSeries& lab, const Travel& travel, const WaveModel& model,
                            const Eigen::Matrix4d& covariance, double r2, const Window& w,
                            WaveFit& fit);
// How the fit ended, and why, into fit.termination and fit.message.
void set_termination(const CeresFit& ceres_fit, const WaveFitOptions& options,
                     const std::string& se_note, WaveFit& fit);

}  // namespace scincus::tracking::wave_fit_steps
