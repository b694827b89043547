#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "analysis/trial_analysis.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "neuromech/kinematic_fields.hpp"
#include "report/trace.hpp"
#include "tracking/field_of_view_output.hpp"

namespace scincus::analysis {
namespace {

report::Series series(std::string title, report::SeriesStyle style, std::string color = "") {
  report::Series s;
  s.title = std::move(title);
  s.style = style;
  s.color = std::move(color);
  return s;
}

// Two lines: on one, the sign convention does not fit beside a 560-px-high axis.
constexpr const char* kLagAxis =
    "phase lag (cycles)\n> 0: onset after maximal convexity of the electrode's side";

// Measured lags with SD and the bootstrap 95 % interval of each mean, and the RFT and DEM
// predictions along the body (broken where they wrap).
report::Figure phase_lag_figure(const TrialAnalysis& a) {
  report::Figure figure;
  figure.name = "phase_lag_vs_position";
  report::Panel panel;
  panel.title = "Neuromechanical phase lag along the body";
  panel.x_label = "electrode position s (SVL)";
  panel.y_label = kLagAxis;
  auto m = series("measured mean ± SD", report::SeriesStyle::errorbars, "#1b5e9e");
  auto ci =
      series("bootstrap 95 % interval of the mean", report::SeriesStyle::errorbars, "#000000");
  ci.line_width = 3.0;
  for (std::size_t e = 0; e < a.table.size(); ++e) {
    const auto& row = a.table[e];
    if (row.n_cycles == 0) continue;
    m.x.push_back(row.s_svl);
    m.y.push_back(row.measured_mean);
    m.y_error.push_back(std::isfinite(row.measured_sd) ? row.measured_sd : 0.0);
    m.labels.push_back(fmt::format("n={}", row.n_cycles));
    if (e < a.measured.size() && std::isfinite(a.measured[e].onset_lag.ci95_low)) {
      ci.x.push_back(row.s_svl);
      ci.y.push_back(row.measured_mean);
      ci.y_low.push_back(a.measured[e].onset_lag.ci95_low);
      ci.y_high.push_back(a.measured[e].onset_lag.ci95_high);
    }
  }
  if (!ci.x.empty()) panel.series.push_back(ci);  // under the means, which stay visible
  panel.series.push_back(m);
  auto prediction = [&](const std::vector<neuromech::ElectrodeLags>& curve, std::string title,
                        report::SeriesStyle style, std::string color) {
    auto line = series(std::move(title), style, std::move(color));
    for (const auto& c : curve) {
      if (c.onset_lag.n > 0) report::append_wrapping(line, c.electrode.s_svl, c.onset_lag.mean);
    }
    panel.series.push_back(line);
  };
  if (!a.curve.empty()) {
    prediction(a.curve, "RFT prediction", report::SeriesStyle::lines, "#c0392b");
  }
  if (a.dem_model) {
    prediction(a.dem_model->along_body, "DEM prediction (swimmer scene)",
               report::SeriesStyle::linespoints, "#2e8b57");
  }
  panel.y_range = std::make_pair(-0.5, 0.5);
  figure.panels = {panel};
  return figure;
}

// The EMG onsets and the times of maximal convexity against position, with their regressions.
report::Figure onset_time_figure(const neuromech::WaveSpeeds& speeds) {
  report::Figure figure;
  figure.name = "onset_time_vs_position";
  report::Panel panel;
  panel.title = fmt::format("Activation and curvature waves: v_EMG / v_curvature = {:.2f}",
                            speeds.ratio.value);
  panel.x_label = "s (mm from snout)";
  panel.y_label = "event time within one cycle (s)";
  auto add = [&](const neuromech::TimeRegression& fit, const std::string& name,
                 const std::string& color) {
    auto points = series(name, report::SeriesStyle::points, color);
    for (std::size_t i = 0; i < fit.times_s.size(); ++i) {
      points.x.push_back(fit.positions_s_m[i] * 1e3);
      points.y.push_back(fit.times_s[i]);
    }
    auto line =
        series(fmt::format("fit: v = {:.3g} ± {:.2g} m/s", fit.speed_m_s.value, fit.speed_m_s.se),
               report::SeriesStyle::lines, color);
    const double s0 = fit.electrode_positions_s_m.front(), s1 = fit.electrode_positions_s_m.back();
    for (double s : {s0, s1}) {
      line.x.push_back(s * 1e3);
      line.y.push_back(fit.intercept_s.value + fit.slope_s_per_m.value * s);
    }
    panel.series.push_back(points);
    panel.series.push_back(line);
  };
  add(speeds.emg, "EMG onsets", "#1b5e9e");
  add(speeds.curvature, "maximal convexity", "#2e8b57");
  figure.panels = {panel};
  return figure;
}

// EMG recorded in volts or millivolts is drawn in µV: surface and fine-wire EMG spans tens to
// hundreds of µV, and "0.00015" tick labels are unreadable.
struct EmgScale {
  double factor = 1.0;
  std::string units;
};
EmgScale emg_display_scale(const std::string& units) {
  if (units == "V") return {1e6, "µV"};
  if (units == "mV") return {1e3, "µV"};
  return {1.0, units};
}

// One panel per electrode: the raw EMG (min/max decimated), its bursts shaded, κ at the electrode.
report::Figure emg_bursts_figure(const TrialAnalysis& a) {
  report::Figure figure;
  figure.name = "emg_bursts_curvature";
  figure.caption = "grey: EMG; red: curvature at the electrode; shaded: detected bursts; " +
                   core::typeset_sign_convention(core::kCurvatureSign);
  const auto& emg = *a.in.emg;
  const EmgScale scale = emg_display_scale(emg.units);
  for (const auto& e : a.electrodes) {
    report::Panel panel;
    panel.title = fmt::format("{} at {:.2f} SVL ({} side)", e.name, e.s_svl, side_name(e.side));
    panel.x_label = "time (s)";
    panel.y_label = fmt::format("EMG ({})", scale.units);
    panel.y2_label = "κ (1/m)";
    auto trace = series("", report::SeriesStyle::lines, "#555555");
    trace.line_width = 0.6;
    report::append_min_max(
        trace, emg.sample_count(), 2000, [&](int i) { return emg.time_offset_s + i / emg.fs_hz; },
        [&](int i) { return scale.factor * emg.samples(e.channel, i); });
    panel.series.push_back(trace);
    try {
      const auto column = neuromech::field_at_position(*a.curvature, e.s_m);
      auto k = series("κ at the electrode", report::SeriesStyle::lines, "#c0392b");
      k.second_axis = true;
      k.x = a.curvature->times_s;
      k.y = column;
      panel.series.push_back(k);
    } catch (const core::InputError&) {
      panel.notes.push_back("electrode outside the curvature field");
    }
    for (const auto& b : a.bursts) {
      if (b.channel == e.channel) panel.shades.push_back({b.onset_s, b.offset_s, "#f4c7a1"});
    }
    panel.key = false;
    figure.panels.push_back(panel);
  }
  figure.height_px = 360;
  return figure;
}

// η and speed against A/λ from the RFT sweep, with this trial's point.
report::Figure sweep_figure(const TrialAnalysis& a) {
  report::Figure figure;
  figure.name = "eta_speed_vs_a_over_lambda";
  report::Panel eta_panel, speed_panel;
  eta_panel.title = "Wave efficiency η (RFT) and this trial";
  eta_panel.x_label = "A / λ";
  eta_panel.y_label = "η = v_x / v_w";
  speed_panel.title = "Forward speed (RFT) and this trial";
  speed_panel.x_label = "A / λ";
  speed_panel.y_label = "speed (body lengths per cycle)";
  auto eta_curve = series("RFT", report::SeriesStyle::linespoints, "#c0392b");
  auto speed_curve = series("RFT", report::SeriesStyle::linespoints, "#c0392b");
  for (const auto& row : a.sweep->rows) {
    if (!row.eta) continue;
    eta_curve.x.push_back(row.value);
    eta_curve.y.push_back(*row.eta);
    speed_curve.x.push_back(row.value);
    speed_curve.y.push_back(row.speed_bl_per_cycle.value_or(kNaN));
  }
  auto eta_point = series("this trial", report::SeriesStyle::errorbars, "#1b5e9e");
  eta_point.x = {a.wave->a_over_lambda.value};
  eta_point.y = {a.wave->eta.value};
  eta_point.y_error = {std::isfinite(a.wave->eta.se) ? a.wave->eta.se : 0.0};
  auto speed_point = series("this trial", report::SeriesStyle::points, "#1b5e9e");
  speed_point.x = {a.wave->a_over_lambda.value};
  speed_point.y = {a.wave->v_x_m_s.value / (a.wave->f_hz.value * a.in.meta.body_length_m)};
  eta_panel.series = {eta_curve, eta_point};
  speed_panel.series = {speed_curve, speed_point};
  figure.panels = {eta_panel, speed_panel};
  figure.height_px = 480;
  return figure;
}

report::Figure heatmap_figure(std::string name, const core::Field& field, report::Heatmap labels) {
  report::Figure figure;
  figure.name = std::move(name);
  labels.field = &field;
  labels.sign_note = core::typeset_sign_convention(field.sign_convention);
  figure.heatmap = labels;
  return figure;
}

}  // namespace

std::vector<report::FigureFiles> render_analysis_figures(const TrialAnalysis& a,
                                                         const AnalysisConfig& config,
                                                         const std::filesystem::path& folder) {
  std::vector<report::FigureFiles> rendered;
  auto render = [&](const report::Figure& figure) {
    auto files = report::render_figure(folder, figure, config.figures);
    if (!files.rendered) core::log().warn("figure {}: {}", figure.name, files.message);
    rendered.push_back(files);
  };
  if (!a.measured.empty()) render(phase_lag_figure(a));
  if (a.speeds) render(onset_time_figure(*a.speeds));
  if (a.in.emg && a.curvature && !a.electrodes.empty()) render(emg_bursts_figure(a));
  std::optional<core::Field> lateral;
  if (a.in.tracks) {
    const double first_marker_s_m = config.curvature.marker_positions_s_m.empty()
                                        ? 0.0
                                        : config.curvature.marker_positions_s_m.front();
    lateral = neuromech::lateral_displacement_field(*a.in.tracks, a.heading_rad, first_marker_s_m);
    for (Eigen::Index k = 0; k < lateral->values.size(); ++k) lateral->values.data()[k] *= 1e3;
    lateral->units = "mm";
    render(heatmap_figure(
        "lateral_displacement_space_time", *lateral,
        {nullptr, "Lateral displacement of the markers", "time (s)", "s along the markers (mm)",
         "lateral displacement (mm), + to the animal's left"}));
  }
  if (a.curvature) {
    render(
        heatmap_figure("curvature_space_time", *a.curvature,
                       {nullptr, "Curvature κ(s,t)", "time (s)", "s from snout (mm)", "κ (1/m)"}));
  }
  if (a.propulsion) {
    render(heatmap_figure("torque_space_time", a.propulsion->torque,
                          {nullptr, "RFT internal torque τ(s,t), one cycle",
                           "time in the model cycle (s)", "s from snout (mm)", "τ (N m)"}));
  }
  if (a.sweep) render(sweep_figure(a));
  if (a.field && !a.first_frame.empty()) {
    // An image, not a plot: the frame with the field drawn on it (tracking draws it).
    report::FigureFiles files;
    files.name = "field_of_view";
    files.png = std::filesystem::absolute(folder) / "field_of_view.png";
    tracking::write_field_of_view_image(files.png, a.first_frame, *a.field, a.first_frame_markers);
    files.rendered = true;
    rendered.push_back(files);
  }
  return rendered;
}

}  // namespace scincus::analysis
