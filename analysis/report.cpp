#include <algorithm>
#include <cmath>
#include <type_traits>

#include <fmt/format.h>

#include "analysis/trial_analysis.hpp"
#include "core/json.hpp"
#include "core/phase.hpp"
#include "core/wave_json.hpp"
#include "report/burst_csv.hpp"
#include "report/csv.hpp"

namespace scincus::analysis {
using core::number_or_null;

std::string side_name(core::Side side) {
  return std::string(core::to_string(side));
}

namespace {

// The DEM-predicted lag's standard error at an electrode (by channel); null without one.
nlohmann::json dem_se(const TrialAnalysis& a, int channel) {
  if (!a.dem_model) return nlohmann::json();
  const auto& at = a.dem_model->at_electrodes;
  const auto& se = a.dem_model->spread.at_electrodes_se;
  for (std::size_t k = 0; k < at.size() && k < se.size(); ++k) {
    if (at[k].electrode.channel == channel) return number_or_null(se[k]);
  }
  return nlohmann::json();
}

}  // namespace

report::HtmlTable write_analysis_tables(const TrialAnalysis& a,
                                        const std::filesystem::path& folder) {
  if (a.wave) {
    report::CsvTable csv{{"parameter", "value", "se", "units"}, {}};
    const core::WaveParameters& wave = *a.wave;
    core::WaveParameters::visit_fields([&](const core::FieldInfo& f, auto member) {
      using M = std::decay_t<decltype(wave.*member)>;
      if constexpr (std::is_same_v<M, core::Estimate>) {
        const core::Estimate& e = wave.*member;
        csv.rows.push_back({f.shown.label, report::cell(e.value), report::cell(e.se), f.unit});
      } else if constexpr (std::is_same_v<M, double>) {
        csv.rows.push_back({f.shown.label, report::cell(wave.*member), "", f.unit});
      }
    });
    report::write_csv(folder / "kinematics.csv", csv);
  }
  if (a.in.emg) {
    std::vector<std::string> names;
    for (const auto& channel : a.in.emg->channels) names.push_back(channel.name);
    const report::CsvTable csv = report::burst_csv(a.bursts, names);
    report::write_csv(folder / "bursts.csv", csv);
  }
  report::HtmlTable comparison_html{
      "Measured versus predicted phase lag (cycles)",
      {"electrode", "s (SVL)", "side", "n cycles", "measured mean", "measured SD", "95 % interval",
       "measured (deg)", "RFT predicted", "residual (measured - RFT)", "DEM predicted"},
      {},
      "tables/comparison.csv"};
  if (!a.measured.empty()) {
    report::CsvTable csv{
        {"channel", "s_svl", "s_m", "side", "n_cycles", "measured_lag_mean", "measured_lag_sd",
         "measured_lag_ci95_low", "measured_lag_ci95_high", "measured_lag_deg", "offset_lag_mean",
         "predicted_lag_rft", "residual_rft", "predicted_lag_dem"},
        {}};
    report::CsvTable cycles_csv{{"channel", "s_svl", "cycle", "onset_s", "t_max_convex_s",
                                 "lag_cycles", "offset_lag_cycles"},
                                {}};
    for (std::size_t e = 0; e < a.measured.size(); ++e) {
      const auto& m = a.measured[e];
      const auto& row = a.table[e];
      const auto residual = neuromech::residual_rft(row);
      csv.rows.push_back(
          {m.electrode.name, report::cell(row.s_svl), report::cell(row.s_m), side_name(row.side),
           std::to_string(row.n_cycles), report::cell(row.measured_mean),
           report::cell(row.measured_sd), report::cell(m.onset_lag.ci95_low),
           report::cell(m.onset_lag.ci95_high),
           report::cell(core::cycles_to_degrees(row.measured_mean)),
           report::cell(m.offset_lag.mean), report::cell(row.predicted_rft.value_or(kNaN)),
           report::cell(residual.value_or(kNaN)), report::cell(row.predicted_dem.value_or(kNaN))});
      comparison_html.rows.push_back(
          {m.electrode.name, report::cell(row.s_svl, 3), side_name(row.side),
           std::to_string(row.n_cycles), report::cell(row.measured_mean, 3),
           report::cell(row.measured_sd, 2),
           std::isfinite(m.onset_lag.ci95_low)
               ? "[" + report::cell(m.onset_lag.ci95_low, 3) + ", " +
                     report::cell(m.onset_lag.ci95_high, 3) + "]"
               : "-",
           report::cell(core::cycles_to_degrees(row.measured_mean), 3),
           row.predicted_rft ? report::cell(*row.predicted_rft, 3) : "-",
           residual ? report::cell(*residual, 3) : "-",
           row.predicted_dem ? report::cell(*row.predicted_dem, 3) : "-"});
      for (const auto& c : m.cycles) {
        cycles_csv.rows.push_back(
            {m.electrode.name, report::cell(row.s_svl), c.cycle ? std::to_string(*c.cycle) : "",
             report::cell(c.onset_s, 9), report::cell(c.t_max_convex_s, 9),
             report::cell(c.lag_cycles), report::cell(c.offset_lag_cycles.value_or(kNaN))});
      }
    }
    report::write_csv(folder / "comparison.csv", csv);
    report::write_csv(folder / "cycles.csv", cycles_csv);
  }
  return comparison_html;
}

nlohmann::json analysis_summary(const TrialAnalysis& a, const AnalysisOutcome& outcome) {
  nlohmann::json summary;
  nlohmann::json kinematics = nlohmann::json::object();
  if (a.wave) {
    kinematics = core::wave_json(*a.wave);  // the same keys as `scincus wave --json`
  }
  nlohmann::json electrode_json = nlohmann::json::array();
  for (std::size_t e = 0; e < a.measured.size(); ++e) {
    const auto& row = a.table[e];
    electrode_json.push_back(
        {{"channel", a.measured[e].electrode.name},
         {"s_svl", row.s_svl},
         {"side", side_name(row.side)},
         {"n_cycles", row.n_cycles},
         {"measured_lag_mean", number_or_null(row.measured_mean)},
         {"measured_lag_sd", number_or_null(row.measured_sd)},
         {"measured_lag_ci95_low", number_or_null(a.measured[e].onset_lag.ci95_low)},
         {"measured_lag_ci95_high", number_or_null(a.measured[e].onset_lag.ci95_high)},
         {"predicted_lag_rft",
          row.predicted_rft ? nlohmann::json(*row.predicted_rft) : nlohmann::json()},
         {"predicted_lag_dem",
          row.predicted_dem ? nlohmann::json(*row.predicted_dem) : nlohmann::json()},
         {"predicted_lag_dem_se", dem_se(a, a.measured[e].electrode.channel)},
         {"bursts_sharing_a_crest", a.measured[e].bursts_sharing_a_crest},
         {"note", a.measured[e].note}});
  }
  summary["trial"] = a.source;
  summary["kinematics"] = kinematics;
  summary["electrodes"] = electrode_json;
  summary["v_emg_m_s"] =
      a.speeds ? number_or_null(a.speeds->emg.speed_m_s.value) : nlohmann::json();
  summary["v_curvature_m_s"] =
      a.speeds ? number_or_null(a.speeds->curvature.speed_m_s.value) : nlohmann::json();
  summary["v_emg_over_v_curvature"] =
      a.speeds ? number_or_null(a.speeds->ratio.value) : nlohmann::json();
  if (a.propulsion) {
    summary["rft"] = {{"eta", a.propulsion->eta},
                      {"speed_bl_per_cycle", a.propulsion->speed_bl_per_cycle},
                      {"medium", a.rft_medium}};
  }
  if (a.dem_model) {
    summary["dem"] = {
        {"eta", a.dem_model->eta},
        {"v_x_m_s", a.dem_model->v_x_m_s},
        {"scene", a.dem_model->scene},
        {"particles", a.dem_model->particles},
        {"bed_source", a.dem_model->bed_source},
        {"bed_file", a.dem_model->bed_file.string()},
        {"termination", std::string(core::to_string(a.dem_model->termination))},
        {"cycles", a.dem_model->spread.cycles},
        {"lag_se_max_along_body", number_or_null(a.dem_model->spread.largest_along_body())}};
  }
  nlohmann::json hum = nlohmann::json::array();
  for (const auto& [channel, report] : a.hum) {
    hum.push_back({{"channel", channel},
                   {"checked", report.checked},
                   {"hum_hz", report.hum_hz ? nlohmann::json(*report.hum_hz) : nlohmann::json()},
                   {"removed", report.removed},
                   {"amplitude_rms", report.amplitude_rms},
                   {"line_ratio", report.line_ratio}});
  }
  summary["emg_hum"] = hum;
  if (a.curvature_choice) {
    const auto& c = *a.curvature_choice;
    summary["curvature_representation"] = {{"chosen", c.representation},
                                           {"graph_rms_m", number_or_null(c.graph_rms_m)},
                                           {"angle_rms_m", number_or_null(c.angle_rms_m)},
                                           {"predictions", c.predictions}};
  }
  summary["skipped"] = outcome.skipped;
  summary["warnings"] = outcome.warnings;
  return summary;
}

void write_analysis_html(const TrialAnalysis& a, const AnalysisConfig& config,
                         const AnalysisOutcome& outcome,
                         const std::vector<report::FigureFiles>& rendered,
                         const report::HtmlTable& comparison_html,
                         const std::filesystem::path& path) {
  report::HtmlReport html;
  // The trial's own name (META's trial id, else the file's stem), not the name of a scratch file.
  html.title =
      "scincus analysis: " + (a.in.meta.trial.empty() ? a.trial.stem().string() : a.in.meta.trial);
  html.summary = {
      fmt::format("animal {}, trial {}, medium {}",
                  a.in.meta.animal.empty() ? "-" : a.in.meta.animal,
                  a.in.meta.trial.empty() ? "-" : a.in.meta.trial,
                  a.in.meta.medium.empty() ? "-" : a.in.meta.medium),
      "Sign convention: " + std::string(core::kCurvatureSign) +
          ". Phase lag = (t_onset - t_max_convex) / T in cycles, wrapped to (-0.5, 0.5]."};
  for (const auto& what : outcome.warnings) html.summary.push_back("Warning: " + what);
  if (a.propulsion) html.summary.push_back("RFT prediction on the medium " + a.rft_medium + ".");
  if (a.dem_model) {
    html.summary.push_back(fmt::format("DEM prediction from {} ({} grains; bed: {}).",
                                       a.dem_model->scene, a.dem_model->particles,
                                       a.dem_model->bed_source));
  }
  if (a.curvature_choice && a.curvature_choice->predictions > 0) {
    const auto& c = *a.curvature_choice;
    html.summary.push_back(fmt::format(
        "Curvature: {} representation (left-out markers predicted to {:.3g} mm RMS; the other "
        "form {:.3g} mm)",
        c.representation, 1e3 * std::min(c.graph_rms_m, c.angle_rms_m),
        1e3 * std::max(c.graph_rms_m, c.angle_rms_m)));
  }
  for (const auto& [channel, hum] : a.hum) {
    if (hum.removed && hum.hum_hz) {
      html.summary.push_back(fmt::format("EMG {}: mains hum at {:.2f} Hz removed (RMS {:.3g} {})",
                                         channel, *hum.hum_hz, hum.amplitude_rms, a.in.emg->units));
    }
  }
  for (const auto& why : outcome.skipped) html.summary.push_back("Skipped: " + why);
  auto figure_entry = [&](const std::string& name, const std::string& caption) {
    for (const auto& f : rendered) {
      if (f.name != name) continue;
      // An image figure (the field of view) has no SVG and no script.
      report::HtmlFigure entry{f.rendered ? "figures/" + name + ".png" : "",
                               f.rendered && !f.svg.empty() ? "figures/" + name + ".svg" : "",
                               f.script.empty() ? "" : "figures/" + name + ".gp", caption};
      if (!f.rendered) entry.caption += " (not rendered: " + f.message + ")";
      return std::optional<report::HtmlFigure>(entry);
    }
    return std::optional<report::HtmlFigure>();
  };
  {
    report::HtmlSection section;
    section.title = "Kinematics";
    if (a.wave) {
      report::HtmlTable t{"Travelling-wave fit (estimate ± standard error)",
                          {"parameter", "value", "SE", "units"},
                          {},
                          "tables/kinematics.csv"};
      const core::WaveParameters& wave = *a.wave;
      core::WaveParameters::visit_fields([&](const core::FieldInfo& f, auto member) {
        using M = std::decay_t<decltype(wave.*member)>;
        const double scale = f.shown.scale;
        if constexpr (std::is_same_v<M, core::Estimate>) {
          const core::Estimate& e = wave.*member;
          t.rows.push_back({f.shown.symbol, report::cell(e.value * scale, 4),
                            report::cell(e.se * scale, 2), f.shown.unit});
        } else if constexpr (std::is_same_v<M, double>) {
          t.rows.push_back({f.shown.symbol, report::cell(wave.*member * scale, 4), "", ""});
        }
      });
      section.tables.push_back(t);
    } else {
      section.paragraphs.push_back("No kinematics: " +
                                   (outcome.skipped.empty() ? "" : outcome.skipped.front()));
    }
    for (auto [name, caption] : {std::pair{"lateral_displacement_space_time",
                                           "Lateral displacement of the markers over time"},
                                 std::pair{"curvature_space_time", "Curvature κ(s,t)"},
                                 std::pair{"field_of_view",
                                           "Field of view: the first tracked frame with the "
                                           "field's boundary (orange), the edge of the searched "
                                           "region inside the margin (green) and the markers "
                                           "tracked in it (red)"}}) {
      if (auto f = figure_entry(name, caption)) section.figures.push_back(*f);
    }
    html.sections.push_back(section);
  }
  if (a.in.emg) {
    report::HtmlSection section;
    section.title = "Muscle activity";
    report::HtmlTable t{
        "Bursts per channel",
        {"channel", "s (SVL)", "side", "bursts", "mean duration (ms)", "mean normalized intensity"},
        {},
        "tables/bursts.csv"};
    for (const auto& e : a.electrodes) {
      int n = 0;
      double duration = 0.0, intensity = 0.0;
      int n_intensity = 0;
      for (const auto& b : a.bursts) {
        if (b.channel != e.channel) continue;
        ++n;
        duration += b.duration_s;
        if (std::isfinite(b.normalized_intensity)) {
          intensity += b.normalized_intensity;
          ++n_intensity;
        }
      }
      t.rows.push_back({e.name, report::cell(e.s_svl, 3), side_name(e.side), std::to_string(n),
                        n ? report::cell(1e3 * duration / n, 3) : "-",
                        n_intensity ? report::cell(intensity / n_intensity, 3) : "-"});
    }
    section.tables.push_back(t);
    if (auto f = figure_entry(
            "emg_bursts_curvature",
            "EMG with detected bursts (shaded) over the curvature at the same position")) {
      section.figures.push_back(*f);
    }
    html.sections.push_back(section);
  }
  {
    report::HtmlSection section;
    section.title = "Phase lag: measured versus predicted";
    if (!a.measured.empty()) {
      section.tables.push_back(comparison_html);
      if (a.speeds) {
        section.paragraphs.push_back(fmt::format(
            "v_EMG = {:.4g} ± {:.2g} m/s, v_curvature = {:.4g} ± {:.2g} m/s, v_EMG / v_curvature = "
            "{:.3f} ± {:.2f}.",
            a.speeds->emg.speed_m_s.value, a.speeds->emg.speed_m_s.se,
            a.speeds->curvature.speed_m_s.value, a.speeds->curvature.speed_m_s.se,
            a.speeds->ratio.value, a.speeds->ratio.se));
      }
      if (a.propulsion) {
        section.paragraphs.push_back(fmt::format(
            "RFT: eta = {:.3f}, speed = {:.3f} body lengths per cycle ({}).", a.propulsion->eta,
            a.propulsion->speed_bl_per_cycle, a.propulsion->message));
      }
    } else {
      section.paragraphs.push_back("The comparison was skipped (see the list above).");
    }
    for (auto [name, caption] :
         {std::pair{"phase_lag_vs_position",
                    "Phase lag versus body position: measured mean ± SD (n cycles), RFT curve"},
          std::pair{
              "onset_time_vs_position",
              "Onset time and maximal-convexity time versus position, with the wave-speed fits"},
          std::pair{"torque_space_time", "RFT internal torque over one cycle"},
          std::pair{"eta_speed_vs_a_over_lambda",
                    "η and speed versus A/λ (RFT) with this trial's point"}}) {
      if (auto f = figure_entry(name, caption)) section.figures.push_back(*f);
    }
    html.sections.push_back(section);
  }
  {
    report::HtmlSection section;
    section.title = "Run";
    report::HtmlTable t{"Time per step", {"step", "seconds"}, {}, ""};
    for (const auto& step : outcome.timings)
      t.rows.push_back({step.step, report::cell(step.seconds, 3)});
    section.tables.push_back(t);
    html.sections.push_back(section);
  }
  html.settings = config.to_json();
  report::write_html(path, html);
}

}  // namespace scincus::analysis
