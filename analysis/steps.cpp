#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "analysis/model_lags.hpp"
#include "analysis/trial_analysis.hpp"
#include "core/body_wave.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/progress.hpp"
#include "core/settings.hpp"
#include "core/trial_file.hpp"
#include "neuromech/cycles.hpp"
#include "neuromech/kinematic_fields.hpp"
#include "rft_model/force_law.hpp"
#include "tracking/curvature.hpp"
#include "tracking/field_of_view_output.hpp"
#include "tracking/pixel_tracks.hpp"
#include "tracking/video_input.hpp"
#include "tracking/video_tracking.hpp"
#include "tracking/wave_fit.hpp"

namespace scincus::analysis {
namespace fs = std::filesystem;
namespace tp = core::trial_paths;

void AnalysisSteps::track_markers() {
  if (!a.in.tracks && a.in.xray) {
    fs::path video = a.in.xray->source_path;
    if (video.is_relative()) video = a.trial.parent_path() / video;
    if (a.in.xray->source_path.empty()) {
      skip("tracking: the trial has no /tracking/markers and names no video");
    } else if (!fs::exists(video)) {
      // A trial that names its video expects kinematics: without them it would enter a pooled
      // report as EMG only, so a moved or missing video fails the trial with its reason.
      throw core::InputError(a.source, "/xray@source_path", video.string(),
                             "an existing video file (the trial has no /tracking/markers)");
    } else if (!(a.in.xray->fps > 0) || !(a.in.xray->px_per_m > 0)) {
      skip("tracking: /xray lacks fps or px_per_m");
    } else {
      tracking::VideoReader reader(video);
      // A bar on stderr when it is a terminal (core::Progress), as `scincus track` draws.
      core::Progress progress("tracking", std::max(1, reader.frame_count_hint()));
      const auto result = tracking::track_video(
          reader, config.tracking, [&](int frame) { progress.set(std::int64_t(frame) + 1); });
      progress.finish();
      a.in.tracks = tracking::to_lab_frame(result.tracks, a.in.xray->fps, a.in.xray->px_per_m);
      core::write_tracks(out, *a.in.tracks);
      core::write_settings(out, "/tracking/settings", config.tracking);
      out.write_attribute(tp::kTracking, "detected_fraction", result.detected_fraction);
      // The field tracking searched, in the file and (with the first frame) in the report.
      tracking::write_field_of_view(out, result.field);
      a.field = result.field;
      const int shown = std::clamp(result.first_frame, 0, std::max(0, result.tracks.frames() - 1));
      tracking::VideoReader frames(video);
      for (int k = 0; k <= shown && frames.read(a.first_frame); ++k) {
      }
      for (int j = 0; j < result.tracks.markers() && shown < result.tracks.frames(); ++j) {
        a.first_frame_markers.emplace_back(result.tracks.x_px(shown, j),
                                           result.tracks.y_px(shown, j));
      }
    }
  } else if (!a.in.tracks) {
    skip("tracking: the trial has neither /tracking/markers nor /xray");
  }
}

void AnalysisSteps::fit_kinematics() {
  if (a.in.tracks) {
    const auto fit = tracking::fit_wave(*a.in.tracks, config.wave_fit, a.source);
    if (!fit.ok()) core::log().warn("{}: wave fit: {}", a.source, fit.message);
    tracking::write_wave_fit(out, fit, config.wave_fit);
    a.wave = fit.wave;
    a.heading_rad = fit.heading_rad;
    tracking::CurvatureOptions options = config.curvature;
    if (options.positions_s_m.empty() && std::isfinite(a.in.meta.body_length_m)) {
      const int n = config.analysis.curvature_positions;
      for (int j = 0; j < n; ++j)
        options.positions_s_m.push_back(a.in.meta.body_length_m * j / (n - 1));
    }
    if (options.marker_positions_s_m.empty() && a.in.emg) {
      warn(
          "curvature: the markers' body positions are not given ([curvature] "
          "marker_positions_s_m): arc length is measured from the first marker, so every "
          "electrode's position, and its lag, is shifted by that marker's distance from the snout");
    }
    if (!std::isfinite(options.heading_rad)) options.heading_rad = a.heading_rad;
    tracking::RepresentationChoice choice;
    a.curvature = tracking::body_curvature(*a.in.tracks, options, &choice);
    if (options.representation == "auto") a.curvature_choice = choice;
    tracking::write_curvature(out, *a.curvature, tracking::segment_angles(*a.in.tracks));
  } else if (a.stored_wave) {
    a.wave = a.stored_wave;
    a.curvature = a.stored_curvature;
  } else {
    skip("kinematics: no marker tracks to fit");
  }
}

void AnalysisSteps::detect_bursts() {
  if (a.in.emg) {
    const auto analysis = emg::analyze_emg(*a.in.emg, config.emg);
    a.bursts = analysis.bursts();
    for (const auto& channel : analysis.channels) {
      a.hum.emplace_back(channel.name, channel.hum);
      for (const auto& text : channel.warnings) warn("emg: channel " + channel.name + ": " + text);
      if (channel.bursts.empty() && channel.warnings.empty()) {
        warn("emg: channel " + channel.name +
             ": no burst detected (silent, or below the threshold)");
      }
    }
    for (const auto& c : analysis.channels) a.rest_intensity.push_back(c.rest_intensity);
    core::write_vector(out, "/emg/rest_intensity", a.rest_intensity, a.in.emg->units);
    core::write_settings(out, "/emg/settings", config.emg);
    double sum = 0.0;
    int n = 0;
    for (const auto& b : a.bursts) {
      if (std::isfinite(b.normalized_intensity)) {
        sum += b.normalized_intensity;
        ++n;
      }
    }
    if (n > 0) outcome.mean_normalized_intensity = sum / n;
  } else {
    skip("emg: the trial has no /emg/raw");
  }
}

void AnalysisSteps::warn_about_clocks() {
  const auto& emg = *a.in.emg;
  const auto& times = a.curvature->times_s;
  if (emg.sample_count() == 0 || times.empty()) return;
  const double emg_from = emg.time_offset_s,
               emg_to = emg.time_offset_s + (emg.sample_count() - 1) / emg.fs_hz;
  const double video_from = times.front(), video_to = times.back();
  if (emg_to < video_from || video_to < emg_from) {
    warn(
        fmt::format("clocks: the EMG ({:.3f} to {:.3f} s) and the video ({:.3f} to {:.3f} s) do "
                    "not overlap; check emg_time_offset_s",
                    emg_from, emg_to, video_from, video_to));
  }
}

void AnalysisSteps::measure_phase_lags() {
  if (a.wave && a.curvature) {
    a.period = neuromech::period_from_wave(*a.wave);
    outcome.f_hz = a.wave->f_hz.value;
    outcome.v_x_m_s = a.wave->v_x_m_s.value;
    outcome.eta = a.wave->eta.value;
    outcome.lambda_m = a.wave->lambda_m.value;
  }
  if (a.in.emg && a.wave && a.curvature) {
    const core::Field& timing = *a.curvature;
    const auto cycles = neuromech::cut_cycles(*a.wave, timing);
    neuromech::assign_cycles(a.bursts, cycles);
    a.measured = neuromech::measure_phase_lags(timing, a.period, a.electrodes, a.bursts, cycles,
                                               config.phase);
    warn_about_clocks();
    for (const auto& lags : a.measured) {
      if (lags.bursts_sharing_a_crest > 0) {
        warn("comparison: electrode " + lags.electrode.name + ": " +
             std::to_string(lags.bursts_sharing_a_crest) +
             " burst(s) matched a convexity maximum that a larger burst also matched, left out "
             "of the lags (noise or a split burst; see tables/bursts.csv)");
      }
      if (lags.onset_lag.n == 0) {
        warn("comparison: electrode " + lags.electrode.name + " matched no burst" +
             (lags.note.empty() ? std::string() : " (" + lags.note + ")") +
             "; check the channel and emg_time_offset_s");
      }
    }
    try {
      a.speeds = neuromech::estimate_wave_speeds(a.measured, a.period);
    } catch (const core::SolveError& error) {
      skip(std::string("wave speeds: ") + error.what());
    }
  } else if (!a.in.emg) {
    skip("comparison: no EMG in the trial (kinematics only)");
  } else {
    skip("comparison: no kinematics to compare the EMG with");
  }
  if (a.in.emg) core::write_bursts(out, a.bursts);
}

void AnalysisSteps::predict_with_rft() {
  if (!config.analysis.rft) {
    skip("rft: disabled by analysis.rft = false");
  } else if (!a.wave || !std::isfinite(a.wave->a_over_lambda.value)) {
    skip("rft: no fitted wave to drive the model");
  } else if (!std::isfinite(a.in.meta.body_length_m) || !std::isfinite(a.in.meta.svl_m)) {
    skip("rft: body length or SVL unknown (set /meta or [analysis] body_length_m, svl_m)");
  } else {
    // "" is the default medium (rft::named_medium: glass_3mm_dem, calibrated from scincus's DEM).
    rft::Medium medium = rft::named_medium(config.analysis.medium_file);
    if (std::isfinite(a.in.meta.depth_m) && medium.granular()) medium.depth_m = a.in.meta.depth_m;
    rft::Body body = config.body;
    body.length_m = a.in.meta.body_length_m;
    rft::WaveSpec spec;
    spec.a_over_lambda = a.wave->a_over_lambda.value;
    spec.f_hz = a.wave->f_hz.value;
    spec.xi =
        core::waves_on_body(body.length_m, a.wave->lambda_m.value, a.wave->a_over_lambda.value);
    rft::PropulsionOptions options = config.rft;
    options.svl_over_length = a.in.meta.svl_m / a.in.meta.body_length_m;
    a.propulsion = rft::solve_propulsion(medium, body, spec, options);
    if (a.propulsion->termination != rft::Termination::converged) {
      skip("rft: " + a.propulsion->message);
      a.propulsion.reset();
    } else {
      const core::BodyWave model(body.length_m, spec.a_over_lambda, spec.xi, spec.f_hz);
      ModelLagInput where;
      where.animal_length_m = body.length_m;
      where.svl_m = a.in.meta.svl_m;
      where.electrodes = a.electrodes;
      const int n = config.analysis.rft_curve_positions;
      for (int j = 0; j < n; ++j)
        where.curve_positions_model_m.push_back(body.length_m *
                                                (0.05 + 0.9 * j / std::max(1, n - 1)));
      where.curve_side = a.electrodes.empty() ? core::Side::left : a.electrodes.front().side;
      where.phase = config.phase;
      auto lags = predict_lags_from_model(a.propulsion->torque, model, where);
      a.predicted = std::move(lags.at_electrodes);
      a.curve = std::move(lags.along_body);
      const std::string group = "/model/rft";
      out.ensure_group(group);
      out.write_attribute(group, "eta", a.propulsion->eta);
      out.write_attribute(group, "speed_bl_per_cycle", a.propulsion->speed_bl_per_cycle);
      out.write_attribute(group, "medium", medium.name);
      a.rft_medium = medium.name + " (" + medium.source + ")";
      out.write_attribute(group, "medium_source", medium.source);
      out.write_attribute(group, "xi", spec.xi);
      core::write_field(out, group, a.propulsion->torque);
      core::write_settings(out, group + "/settings", options);
      if (config.analysis.sweep) {
        a.sweep = rft::run_sweep(medium, body, spec, options, rft::SweepParameter::a_over_lambda,
                                 config.analysis.sweep_from, config.analysis.sweep_to,
                                 config.analysis.sweep_steps);
      }
    }
  }
}

void AnalysisSteps::predict_with_dem_model() {
  if (!config.analysis.dem) {
    skip("dem: not requested (analysis.dem = false)");
  } else if (!a.wave || !std::isfinite(a.wave->a_over_lambda.value)) {
    skip("dem: no fitted wave to drive the swimmer");
  } else if (!std::isfinite(a.in.meta.body_length_m) || !std::isfinite(a.in.meta.svl_m)) {
    skip("dem: body length or SVL unknown (set /meta or [analysis] body_length_m, svl_m)");
  } else {
    DemPredictionInput input;
    const auto& settings = config.analysis;
    input.scene = settings.dem_scene;
    input.bed = settings.dem_bed;
    if (settings.dem_bed_cache) input.bed_cache = default_bed_cache_dir();
    input.threads = settings.dem_threads;
    input.a_over_lambda = a.wave->a_over_lambda.value;
    input.xi = core::waves_on_body(a.in.meta.body_length_m, a.wave->lambda_m.value,
                                   a.wave->a_over_lambda.value);
    input.f_hz = a.wave->f_hz.value;
    input.body_length_m = a.in.meta.body_length_m;
    input.svl_m = a.in.meta.svl_m;
    input.cycles = config.analysis.dem_cycles;
    input.electrodes = a.electrodes;
    input.curve_positions = config.analysis.rft_curve_positions;
    if (!a.electrodes.empty()) input.curve_side = a.electrodes.front().side;
    input.phase = config.phase;
    // The shipped scene's head nears the end wall after about 2.5 cycles (its header says so).
    if (settings.dem_scene.empty() && settings.dem_cycles > 2.0) {
      warn(
          fmt::format("dem: the default scene ({}) runs {} cycles after the first half; its "
                      "swimmer nears the end wall after about 2, so the last cycles are slowed",
                      kDefaultDemScene, settings.dem_cycles));
    }
    a.dem_model = predict_with_dem(input);
    if (!a.dem_model->bed_note.empty()) warn("dem: " + a.dem_model->bed_note);
    // The settledness a prediction should have before it is compared with measured lags.
    constexpr double kLagSeLimit = 0.03;  // cycles
    const double se = a.dem_model->spread.largest_along_body();
    if (!(se <= kLagSeLimit)) {
      warn(fmt::format(
          "dem: the predicted lag's standard error from the {} simulated cycles reaches {} "
          "cycles along the body (above {}): more dem_cycles, or a larger scene, would settle it",
          a.dem_model->spread.cycles, std::isfinite(se) ? fmt::format("{:.3f}", se) : "n/a",
          kLagSeLimit));
    }
    if (a.dem_model->termination != core::Termination::converged) {
      warn("dem: " + std::string(core::to_string(a.dem_model->termination)) + ": " +
           a.dem_model->message);
    }
    const std::string group = "/model/dem";
    out.ensure_group(group);
    out.write_attribute(group, "eta", a.dem_model->eta);
    out.write_attribute(group, "v_x_m_s", a.dem_model->v_x_m_s);
    out.write_attribute(group, "scene", a.dem_model->scene);
    out.write_attribute(group, "model_length_m", a.dem_model->model_length_m);
    out.write_attribute(group, "particles", double(a.dem_model->particles));
    out.write_attribute(group, "bed_source", a.dem_model->bed_source);
    out.write_attribute(group, "bed_file", a.dem_model->bed_file.string());
    out.write_attribute(group, "termination",
                        std::string(core::to_string(a.dem_model->termination)));
    out.write_attribute(group, "cycles", double(a.dem_model->spread.cycles));
    out.write_attribute(group, "lag_se_max_along_body", a.dem_model->spread.largest_along_body());
    core::write_field(out, group, a.dem_model->torque);
  }
}

void AnalysisSteps::compare() {
  a.table = neuromech::comparison_table(
      a.measured, a.predicted.empty() ? nullptr : &a.predicted,
      a.dem_model && !a.dem_model->at_electrodes.empty() ? &a.dem_model->at_electrodes : nullptr);
  outcome.table = a.table;
  if (!a.measured.empty()) {
    core::write_phase_lags(out, a.table);
    std::vector<double> residuals;
    for (const auto& row : a.table)
      residuals.push_back(neuromech::residual_rft(row).value_or(kNaN));
    core::write_vector(out, "/comparison/residual_rft", residuals, "cycles");
    if (a.speeds) {
      out.write_attribute(tp::kComparison, "v_emg_m_s", a.speeds->emg.speed_m_s.value);
      out.write_attribute(tp::kComparison, "v_curvature_m_s", a.speeds->curvature.speed_m_s.value);
      out.write_attribute(tp::kComparison, "v_emg_over_v_curvature", a.speeds->ratio.value);
    }
    core::write_settings(out, "/comparison/settings", config.phase);
  }
  out.flush();
}

}  // namespace scincus::analysis
