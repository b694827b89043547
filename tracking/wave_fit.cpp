#include "tracking/wave_fit.hpp"

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/settings.hpp"
#include "core/trial_file.hpp"
#include "tracking/wave_fit_steps.hpp"

namespace scincus::tracking {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

std::string_view to_string(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::none:
      return "none";
    case RobustLoss::huber:
      return "huber";
    case RobustLoss::cauchy:
      return "cauchy";
  }
  return "unknown";
}

bool parse(std::string_view text, RobustLoss& loss) {
  if (text == "none")
    loss = RobustLoss::none;
  else if (text == "huber")
    loss = RobustLoss::huber;
  else if (text == "cauchy")
    loss = RobustLoss::cauchy;
  else
    return false;
  return true;
}

void WaveFitOptions::validate() const {
  auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw core::InputError("", field, core::format_value(value), rule);
  };
  require(!std::isnan(start_s), "start_s", start_s, "must be a number");
  require(end_s >= start_s, "end_s", end_s, "must be >= start_s");
  require(loss_scale_sigma > 0.0 && std::isfinite(loss_scale_sigma), "loss_scale_sigma",
          loss_scale_sigma, "must be finite and > 0");
  require(function_tolerance > 0.0 && function_tolerance < 1.0, "function_tolerance",
          function_tolerance, "must be in (0, 1)");
  require(parameter_tolerance > 0.0 && parameter_tolerance < 1.0, "parameter_tolerance",
          parameter_tolerance, "must be in (0, 1)");
  require(max_iterations >= 1, "max_iterations", max_iterations, "must be >= 1");
  require(min_cycles > 0.0, "min_cycles", min_cycles, "must be > 0");
  require(min_wavelength_fraction > 0.0, "min_wavelength_fraction", min_wavelength_fraction,
          "must be > 0");
  require(max_nyquist_fraction > 0.0 && max_nyquist_fraction <= 1.0, "max_nyquist_fraction",
          max_nyquist_fraction, "must be in (0, 1]");
  require(min_r2 <= 1.0, "min_r2", min_r2, "must be <= 1");
  require(min_markers >= 3, "min_markers", min_markers, "must be >= 3");
  require(std::isnan(initial_f_hz) || initial_f_hz > 0.0, "initial_f_hz", initial_f_hz,
          "must be > 0 (or NaN: from the FFT)");
  require(std::isnan(initial_lambda_m) || initial_lambda_m > 0.0, "initial_lambda_m",
          initial_lambda_m, "must be > 0 (or NaN: from the phase slope)");
}

// The five steps of wave_fit.hpp, each in tracking/wave_fit_steps.cpp: this sequences and times
// them.
WaveFit fit_wave(const core::MarkerTracks& tracks, const WaveFitOptions& options,
                 const std::string& source) {
  using namespace wave_fit_steps;
  options.validate();
  const auto guess_start = Clock::now();
  WaveFit fit;
  if (!(std::isfinite(tracks.fps) && tracks.fps > 0.0)) {
    throw core::InputError(source, "fps", core::format_value(tracks.fps), "must be > 0");
  }
  const Window w = select_window(tracks, options, source);
  const LabSeries lab = lab_series(tracks, w, source);

  // Steps 1 and 2: heading and forward speed, first as straight lines (f unknown yet), and the
  // co-moving coordinates they give.
  Travel travel = heading_and_speed(lab, w, 0.0);
  std::vector<Observation> observations = co_moving(tracks, w, lab, travel);
  // Step 3: initial f; with f known, steps 1 and 2 again, the forward speed free of the markers'
  // periodic wobble along the body.
  const double f0 = initial_frequency(observations, w, options, source);
  travel = heading_and_speed(lab, w, f0);
  observations = co_moving(tracks, w, lab, travel);
  refuse_undetermined_frequency(f0, w, options, source);
  // Step 3: initial λ and A.
  const InitialGuess guess = initial_wavelength_and_amplitude(observations, w, f0, options, source);
  fit.initial_f_hz = guess.f_hz;
  fit.initial_lambda_m = guess.lambda_m;
  fit.initial_amplitude_m = guess.amplitude_m;

  // Step 4: the Ceres fit.
  WaveModel model = start_model(guess, observations, options, w.frames.size());
  const double sigma = noise_sigma_at_start(observations, model, options, guess.amplitude_m);
  fit.guess_s = seconds_since(guess_start);
  const auto solve_start = Clock::now();
  CeresFit ceres_fit(options, sigma);
  add_frame_residuals(ceres_fit, observations, model, options);
  solve(ceres_fit, model, observations, options);
  fit.solve_s = seconds_since(solve_start);
  fit.iterations = ceres_fit.iterations;
  canonicalize_signs(model);
  fit.phase_rad = model.parameters[3];
  fit.heading_rad = travel.heading_rad;
  fit.observations = int(observations.size());
  fit.times_s = w.times_s;

  // Step 5: R², the refusals on the fitted values, standard errors.
  const double r2 =
      goodness_of_fit(observations, ceres_fit.residuals, options, w.frames.size(), fit);
  refuse_undetermined_fit(model, ceres_fit.usable, w, guess, options, source);
  const auto covariance_start = Clock::now();
  const StandardErrors errors =
      standard_errors(ceres_fit, model, options, fit.observations, int(w.frames.size()));
  fit.standard_errors_ok = errors.ok;
  fit.covariance_s = seconds_since(covariance_start);
  derive_wave_parameters(lab, travel, model, errors.covariance, r2, w, fit);
  set_termination(ceres_fit, options, errors.note, fit);
  return fit;
}

void write_wave_fit(core::Hdf5File& file, const WaveFit& fit, const WaveFitOptions& options) {
  core::write_wave(file, fit.wave);
  const std::string group = core::trial_paths::kKinematics;
  file.write_attribute(group, "termination", std::string(to_string(fit.termination)));
  file.write_attribute(group, "message", fit.message);
  file.write_attribute(group, "heading_rad", fit.heading_rad);
  file.write_attribute(group, "phase_rad", fit.phase_rad);
  file.write_attribute(group, "standard_errors_ok", std::int64_t(fit.standard_errors_ok));
  core::write_vector(file, group + "/r2_per_frame", fit.r2_per_frame, "1");
  core::write_vector(file, group + "/r2_times_s", fit.times_s, "s");
  core::write_settings(file, group + "/wave_fit_settings", options);
}

}  // namespace scincus::tracking
