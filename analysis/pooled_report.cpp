// The pooled report of `scincus batch`: what labs test across recordings.
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include <fmt/format.h>

#include "analysis/pipeline.hpp"
#include "core/atomic_directory.hpp"
#include "core/error.hpp"
#include "neuromech/pooling.hpp"
#include "neuromech/regression.hpp"
#include "report/csv.hpp"
#include "report/html.hpp"

namespace scincus::analysis {
namespace fs = std::filesystem;

namespace {

const char* kPalette[] = {"#1b5e9e", "#c0392b", "#2e8b57", "#8e44ad",
                          "#d35400", "#16a085", "#7f8c8d", "#b7950b"};

// One point per trial coloured per animal, a regression line and its 95 % band.
report::Figure relation_figure(
    const std::string& name, const std::string& title, const std::string& x_label,
    const std::string& y_label, const std::vector<AnalysisOutcome>& trials,
    const std::function<std::optional<double>(const AnalysisOutcome&)>& x_of,
    const std::function<std::optional<double>(const AnalysisOutcome&)>& y_of, std::string& fit_text,
    report::CsvTable& fits) {
  report::Panel panel;
  panel.title = title;
  panel.x_label = x_label;
  panel.y_label = y_label;
  std::map<std::string, report::Series> by_animal;
  std::vector<double> xs, ys;
  for (const auto& t : trials) {
    const auto x = x_of(t), y = y_of(t);
    if (!x || !y || !std::isfinite(*x) || !std::isfinite(*y)) continue;
    auto& s = by_animal[t.animal];
    if (s.title.empty()) {
      s.title = "animal " + t.animal;
      s.style = report::SeriesStyle::points;
      s.color = kPalette[(by_animal.size() - 1) % std::size(kPalette)];
    }
    s.x.push_back(*x);
    s.y.push_back(*y);
    xs.push_back(*x);
    ys.push_back(*y);
  }
  for (auto& [animal, s] : by_animal) panel.series.push_back(s);
  fit_text = "fewer than 3 trials with both values: no regression";
  try {
    const auto fit = neuromech::linear_fit(xs, ys, name.c_str());
    const double lo = *std::min_element(xs.begin(), xs.end()),
                 hi = *std::max_element(xs.begin(), xs.end());
    report::Series line, upper, lower;
    line.title = fmt::format("fit: slope {:.4g} ± {:.2g}", fit.slope.value, fit.slope.se);
    line.style = report::SeriesStyle::lines;
    line.color = "#000000";
    upper.style = lower.style = report::SeriesStyle::lines;
    upper.color = lower.color = "#888888";
    upper.title = "95 % confidence band";
    for (int i = 0; i <= 20; ++i) {
      const double x = lo + (hi - lo) * i / 20.0;
      line.x.push_back(x);
      line.y.push_back(fit.at(x));
      upper.x.push_back(x);
      upper.y.push_back(fit.at(x) + fit.band_half_width(x));
      lower.x.push_back(x);
      lower.y.push_back(fit.at(x) - fit.band_half_width(x));
    }
    panel.series.push_back(line);
    panel.series.push_back(upper);
    panel.series.push_back(lower);
    fit_text =
        fmt::format("slope {:.4g} ± {:.2g} (SE), intercept {:.4g} ± {:.2g}, n = {}",
                    fit.slope.value, fit.slope.se, fit.intercept.value, fit.intercept.se, fit.n);
    fits.rows.push_back({name, report::cell(fit.slope.value), report::cell(fit.slope.se),
                         report::cell(fit.intercept.value), report::cell(fit.intercept.se),
                         std::to_string(fit.n)});
  } catch (const core::SolveError&) {
    panel.notes.push_back(fit_text);
  }
  report::Figure figure;
  figure.name = name;
  figure.panels = {panel};
  return figure;
}

}  // namespace

void write_pooled_report(const std::vector<AnalysisOutcome>& trials,
                         const std::vector<std::pair<std::string, std::string>>& failures,
                         const AnalysisConfig& config, const fs::path& out_dir) {
  core::AtomicDirectory folder(out_dir);
  const fs::path& staging = folder.staging();
  const fs::path figures = staging / "figures";
  report::HtmlReport html;
  html.title = "scincus batch: pooled report";
  html.summary.push_back(
      fmt::format("{} trials analyzed, {} failed.", trials.size(), failures.size()));
  for (const auto& [trial, error] : failures)
    html.summary.push_back("Failed: " + trial + ": " + error);

  // Pooled phase lags: mean of animal means, SD across animals.
  std::vector<neuromech::TrialLags> lags;
  for (const auto& t : trials) lags.push_back({t.animal, t.trial, t.table});
  const auto pooled = neuromech::pool_phase_lags(lags);
  report::HtmlSection lag_section;
  lag_section.title = "Phase lag pooled across animals";
  report::HtmlTable lag_table{"Mean of animal means ± SD across animals (cycles)",
                              {"s (SVL)", "side", "mean", "SD across animals", "animals", "trials",
                               "cycles", "RFT predicted"},
                              {},
                              "tables/pooled_phase_lag.csv"};
  report::CsvTable lag_csv{{"s_svl", "side", "mean_cycles", "sd_across_animals", "n_animals",
                            "n_trials", "n_cycles", "predicted_rft_mean"},
                           {}};
  report::Series pooled_series;
  pooled_series.title = "mean of animal means ± SD across animals";
  pooled_series.style = report::SeriesStyle::errorbars;
  for (const auto& p : pooled) {
    const std::string side(core::to_string(p.side));
    lag_table.rows.push_back({report::cell(p.s_svl, 3), side, report::cell(p.mean, 3),
                              report::cell(p.sd_across_animals, 2), std::to_string(p.n_animals),
                              std::to_string(p.n_trials), std::to_string(p.n_cycles),
                              p.predicted_rft_mean ? report::cell(*p.predicted_rft_mean, 3) : "-"});
    lag_csv.rows.push_back({report::cell(p.s_svl), side, report::cell(p.mean),
                            report::cell(p.sd_across_animals), std::to_string(p.n_animals),
                            std::to_string(p.n_trials), std::to_string(p.n_cycles),
                            report::cell(p.predicted_rft_mean.value_or(NAN))});
    pooled_series.x.push_back(p.s_svl);
    pooled_series.y.push_back(p.mean);
    pooled_series.y_error.push_back(std::isfinite(p.sd_across_animals) ? p.sd_across_animals : 0.0);
    pooled_series.labels.push_back(
        fmt::format("{} animal{}", p.n_animals, p.n_animals == 1 ? "" : "s"));
  }
  report::write_csv(staging / "tables/pooled_phase_lag.csv", lag_csv);
  lag_section.tables.push_back(lag_table);
  std::vector<std::pair<report::Figure, std::string>> figure_list;
  {
    report::Figure figure;
    figure.name = "pooled_phase_lag";
    report::Panel panel;
    panel.title = "Phase lag pooled across animals";
    panel.x_label = "electrode position s (SVL)";
    panel.y_label = "phase lag (cycles)\n> 0: onset after maximal convexity";
    panel.series = {pooled_series};
    panel.y_range = std::make_pair(-0.5, 0.5);
    figure.panels = {panel};
    figure_list.emplace_back(figure, "Pooled phase lag versus position");
  }
  std::string intensity_f_text, intensity_depth_text, speed_text;
  // The regressions as numbers (a relation with fewer than 3 trials has no row).
  report::CsvTable fits{{"relation", "slope", "slope_se", "intercept", "intercept_se", "n"}, {}};
  figure_list.emplace_back(
      relation_figure(
          "intensity_vs_frequency", "Normalized burst intensity versus frequency",
          "undulation frequency f (Hz)", "mean normalized burst intensity", trials,
          [](const AnalysisOutcome& t) { return t.f_hz; },
          [](const AnalysisOutcome& t) { return t.mean_normalized_intensity; }, intensity_f_text,
          fits),
      "Normalized burst intensity versus undulation frequency");
  figure_list.emplace_back(relation_figure(
                               "intensity_vs_depth", "Normalized burst intensity versus depth",
                               "depth (m, trial metadata)", "mean normalized burst intensity",
                               trials, [](const AnalysisOutcome& t) { return t.depth_m; },
                               [](const AnalysisOutcome& t) { return t.mean_normalized_intensity; },
                               intensity_depth_text, fits),
                           "Normalized burst intensity versus depth");
  figure_list.emplace_back(
      relation_figure(
          "speed_vs_frequency", "Forward speed versus frequency (slope = η)",
          "undulation frequency f (Hz)", "forward speed v_x / λ (wavelengths per s)", trials,
          [](const AnalysisOutcome& t) { return t.f_hz; },
          [](const AnalysisOutcome& t) -> std::optional<double> {
            if (!t.v_x_m_s || !t.lambda_m) return std::nullopt;
            return *t.v_x_m_s / *t.lambda_m;
          },
          speed_text, fits),
      "Forward speed (in wavelengths per second) versus frequency: the slope is η");
  for (const auto& [figure, caption] : figure_list) {
    const auto files = report::render_figure(figures, figure, config.figures);
    report::HtmlFigure entry{files.rendered ? "figures/" + figure.name + ".png" : "",
                             files.rendered ? "figures/" + figure.name + ".svg" : "",
                             "figures/" + figure.name + ".gp", caption};
    if (!files.rendered) entry.caption += " (not rendered: " + files.message + ")";
    lag_section.figures.push_back(entry);
  }
  lag_section.paragraphs = {"Intensity versus frequency: " + intensity_f_text,
                            "Intensity versus depth: " + intensity_depth_text,
                            "Speed versus frequency: " + speed_text};
  html.sections.push_back(lag_section);

  report::HtmlSection trial_section;
  trial_section.title = "Trials";
  report::HtmlTable trial_table{"Per-trial results",
                                {"trial", "animal", "f (Hz)", "η", "v_EMG / v_curvature", "report"},
                                {},
                                "tables/trials.csv"};
  report::CsvTable trial_csv{{"trial", "animal", "f_hz", "eta", "v_x_m_s", "depth_m",
                              "mean_normalized_intensity", "v_emg_over_v_curvature"},
                             {}};
  for (const auto& t : trials) {
    const auto ratio = t.summary.value("v_emg_over_v_curvature", nlohmann::json());
    const std::string ratio_text = ratio.is_number() ? report::cell(ratio.get<double>(), 3) : "-";
    trial_table.rows.push_back({t.trial, t.animal, report::cell(t.f_hz.value_or(NAN), 4),
                                report::cell(t.eta.value_or(NAN), 3), ratio_text,
                                t.out_dir.filename().string() + "/index.html"});
    trial_csv.rows.push_back(
        {t.trial, t.animal, report::cell(t.f_hz.value_or(NAN)), report::cell(t.eta.value_or(NAN)),
         report::cell(t.v_x_m_s.value_or(NAN)), report::cell(t.depth_m.value_or(NAN)),
         report::cell(t.mean_normalized_intensity.value_or(NAN)), ratio_text});
  }
  report::write_csv(staging / "tables/trials.csv", trial_csv);
  report::write_csv(staging / "tables/pooled_regressions.csv", fits);
  trial_section.tables.push_back(trial_table);
  html.sections.push_back(trial_section);
  html.settings = config.to_json();
  report::write_html(staging / "index.html", html);
  folder.commit();
}

}  // namespace scincus::analysis
