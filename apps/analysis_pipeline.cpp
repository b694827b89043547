#include "apps/analysis_pipeline.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <map>
#include <random>

#include <fmt/format.h>

#include "apps/cli_support.hpp"
#include "core/body_wave.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/phase.hpp"
#include "core/settings.hpp"
#include "core/trial_file.hpp"
#include "neuromech/cycles.hpp"
#include "neuromech/kinematic_fields.hpp"
#include "neuromech/pooling.hpp"
#include "neuromech/wave_speeds.hpp"
#include "report/csv.hpp"
#include "report/html.hpp"
#include "rft_model/force_law.hpp"
#include "rft_model/sweep.hpp"
#include "tracking/pixel_tracks.hpp"
#include "tracking/video_input.hpp"

namespace scincus::apps {
namespace fs = std::filesystem;
namespace tp = core::trial_paths;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class Stopwatch {
 public:
  explicit Stopwatch(std::vector<StepTiming>& timings) : timings_(timings) {}
  void lap(const std::string& step) {
    const auto now = std::chrono::steady_clock::now();
    timings_.push_back({step, std::chrono::duration<double>(now - last_).count()});
    last_ = now;
  }

 private:
  std::vector<StepTiming>& timings_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// Removes a staging folder unless it was committed.
class StagingGuard {
 public:
  explicit StagingGuard(fs::path path) : path_(std::move(path)) {}
  ~StagingGuard() {
    if (!released_) {
      std::error_code ec;
      fs::remove_all(path_, ec);
    }
  }
  void release() { released_ = true; }

 private:
  fs::path path_;
  bool released_ = false;
};

}  // namespace

// ---------------------------------------------------------------------------------- configuration

nlohmann::json AnalysisConfig::to_json() const {
  nlohmann::json json;
  json["config_file"] = source.empty() ? std::string("(defaults)") : source;
  json["analysis"] = core::settings_to_json(analysis);
  nlohmann::json electrode_list = nlohmann::json::array();
  for (const auto& e : electrodes) {
    electrode_list.push_back({{"channel", e.channel}, {"s_svl", e.s_svl}, {"side", e.side}});
  }
  json["electrodes"] = electrode_list.empty() ? nlohmann::json("from the trial file")
                                              : nlohmann::json(electrode_list.dump());
  json["tracking"] = core::settings_to_json(tracking);
  json["wave_fit"] = core::settings_to_json(wave_fit);
  json["curvature"] = core::settings_to_json(curvature);
  json["emg"] = core::settings_to_json(emg);
  json["phase"] = core::settings_to_json(phase);
  json["body"] = core::settings_to_json(body);
  json["rft"] = core::settings_to_json(rft);
  json["figures"] = core::settings_to_json(figures);
  return json;
}

AnalysisConfig load_analysis_config(const fs::path& path) {
  AnalysisConfig config;
  config.source = path.string();
  const toml::table root = core::load_toml(path);
  const std::string file = path.string();
  static const char* kSections[] = {"analysis", "electrodes", "tracking", "wave_fit", "curvature",
                                    "emg",      "phase",      "body",     "rft",      "figures"};
  for (const auto& [key, node] : root) {
    const std::string name(key.str());
    if (std::find(std::begin(kSections), std::end(kSections), name) == std::end(kSections)) {
      throw core::InputError(file, name + " (" + core::where(node) + ")", "",
                             "a known section: analysis, electrodes, tracking, wave_fit, "
                             "curvature, emg, phase, body, rft, figures");
    }
  }
  auto section = [&](const char* name, auto& options) {
    const toml::node* node = root.get(name);
    if (!node) return;
    const toml::table* table = node->as_table();
    if (!table)
      throw core::InputError(file, std::string(name) + " (" + core::where(*node) + ")", "",
                             "a table");
    core::load_settings(*table, file, name, options);
  };
  section("analysis", config.analysis);
  section("tracking", config.tracking);
  section("wave_fit", config.wave_fit);
  section("curvature", config.curvature);
  section("emg", config.emg);
  section("phase", config.phase);
  section("body", config.body);
  section("rft", config.rft);
  section("figures", config.figures);
  if (const toml::node* node = root.get("electrodes")) {
    const toml::array* array = node->as_array();
    if (!array) {
      throw core::InputError(file, "electrodes (" + core::where(*node) + ")", "",
                             "an array of tables [[electrodes]]");
    }
    int index = 0;
    for (const auto& element : *array) {
      const std::string field = fmt::format("electrodes[{}] ({})", index++, core::where(element));
      const toml::table* table = element.as_table();
      if (!table) throw core::InputError(file, field, "", "a table with channel, s_svl, side");
      ElectrodeConfig electrode;
      for (const auto& [key, value] : *table) {
        const std::string k(key.str());
        if (k == "channel") {
          if (value.is_string())
            electrode.channel = *value.value<std::string>();
          else if (value.is_integer())
            electrode.channel = std::to_string(*value.value<std::int64_t>());
          else
            throw core::InputError(file, field + ".channel", "", "a channel name or 1-based index");
        } else if (k == "s_svl") {
          if (!value.is_number()) throw core::InputError(file, field + ".s_svl", "", "a number");
          electrode.s_svl = *value.value<double>();
        } else if (k == "side") {
          if (!value.is_string())
            throw core::InputError(file, field + ".side", "", "left or right");
          electrode.side = *value.value<std::string>();
          if (!core::parse_side(electrode.side)) {
            throw core::InputError(file, field + ".side", electrode.side, "left or right");
          }
        } else {
          throw core::InputError(file, field + "." + k, "", "unknown key (channel, s_svl, side)");
        }
      }
      if (electrode.channel.empty())
        throw core::InputError(file, field + ".channel", "missing", "a channel");
      if (!std::isfinite(electrode.s_svl) || electrode.s_svl < 0) {
        throw core::InputError(file, field + ".s_svl", core::format_value(electrode.s_svl),
                               "a position in SVL >= 0");
      }
      if (electrode.side.empty())
        throw core::InputError(file, field + ".side", "missing", "left or right");
      config.electrodes.push_back(electrode);
    }
  }
  tracking::validate(config.tracking);
  config.wave_fit.validate();
  rft::validate(config.rft);
  rft::validate(config.body);
  if (config.analysis.curvature_positions < 3) {
    throw core::InputError(file, "analysis.curvature_positions",
                           std::to_string(config.analysis.curvature_positions), "at least 3");
  }
  if (config.analysis.sweep_steps < 2) {
    throw core::InputError(file, "analysis.sweep_steps",
                           std::to_string(config.analysis.sweep_steps), "at least 2");
  }
  return config;
}

// ------------------------------------------------------------------------------ atomic folders

fs::path staging_directory(const fs::path& destination) {
  std::random_device device;
  const fs::path parent = destination.has_parent_path() ? destination.parent_path() : fs::path(".");
  fs::create_directories(parent);
  const fs::path staging =
      parent /
      fmt::format(".{}.staging-{}-{}", destination.filename().string(), ::getpid(), device());
  fs::create_directories(staging);
  return staging;
}

void commit_directory(const fs::path& staging, const fs::path& destination) {
  std::error_code ec;
  fs::path aside;
  if (fs::exists(destination)) {
    aside = destination.parent_path() /
            fmt::format(".{}.old-{}", destination.filename().string(), ::getpid());
    fs::remove_all(aside, ec);
    fs::rename(destination, aside);
  }
  fs::rename(staging, destination);
  if (!aside.empty()) fs::remove_all(aside, ec);
}

// ------------------------------------------------------------------------------------- analysis

namespace {

struct Inputs {
  core::TrialMeta meta;
  std::optional<core::XrayInfo> xray;
  std::optional<core::MarkerTracks> tracks;
  std::optional<core::EmgRecording> emg;
};

// Electrode map: the config's [[electrodes]] override the trial's channel table.
void apply_electrode_map(core::EmgRecording& recording, const AnalysisConfig& config) {
  for (const auto& e : config.electrodes) {
    int index = -1;
    for (int c = 0; c < int(recording.channels.size()); ++c) {
      if (recording.channels[std::size_t(c)].name == e.channel) index = c;
    }
    if (index < 0) {
      char* end = nullptr;
      const long number = std::strtol(e.channel.c_str(), &end, 10);
      if (end && *end == '\0' && number >= 1 && number <= long(recording.channels.size())) {
        index = int(number - 1);
      }
    }
    if (index < 0) {
      throw core::InputError(config.source, "electrodes.channel", e.channel,
                             "a channel of the recording (name or 1-based index)");
    }
    recording.channels[std::size_t(index)].s_svl = e.s_svl;
    recording.channels[std::size_t(index)].side = core::parse_side(e.side);
  }
}

std::string side_name(core::Side side) {
  return std::string(core::to_string(side));
}

report::Series series(std::string title, report::SeriesStyle style, std::string color = "") {
  report::Series s;
  s.title = std::move(title);
  s.style = style;
  s.color = std::move(color);
  return s;
}

constexpr const char* kLagAxis =
    "phase lag (cycles); > 0: onset after maximal convexity of the electrode's side";

}  // namespace

AnalysisOutcome analyze_trial(const fs::path& trial, const AnalysisConfig& config,
                              const fs::path& out_dir) {
  AnalysisOutcome outcome;
  outcome.out_dir = out_dir;
  Stopwatch watch(outcome.timings);
  auto skip = [&](const std::string& why) {
    outcome.skipped.push_back(why);
    core::log().info("{}: skipped {}", trial.string(), why);
  };
  const std::string source = trial.string();

  // ---- inputs (read-only)
  Inputs in;
  std::optional<core::WaveParameters> stored_wave;
  std::optional<core::Field> stored_curvature;
  {
    const core::Hdf5File file = core::open_trial(trial);
    core::check_trial_schema(file);
    if (file.exists(tp::kMeta)) in.meta = core::read_meta(file);
    if (file.exists(tp::kXray)) in.xray = core::read_xray(file);
    if (file.exists(tp::kMarkers)) in.tracks = core::read_tracks(file);
    if (file.exists(tp::kEmgRaw)) in.emg = core::read_emg(file);
    if (file.has_attribute(tp::kKinematics, "f_hz") && file.exists(tp::kCurvature)) {
      stored_wave = core::read_wave(file);
      stored_curvature = core::read_field(file, tp::kKinematics, "curvature");
    }
  }
  if (std::isfinite(config.analysis.svl_m)) in.meta.svl_m = config.analysis.svl_m;
  if (std::isfinite(config.analysis.body_length_m))
    in.meta.body_length_m = config.analysis.body_length_m;
  if (std::isfinite(config.analysis.depth_m)) in.meta.depth_m = config.analysis.depth_m;
  outcome.animal = in.meta.animal.empty() ? trial.stem().string() : in.meta.animal;
  outcome.trial = in.meta.trial.empty() ? trial.stem().string() : in.meta.trial;
  if (std::isfinite(in.meta.depth_m)) outcome.depth_m = in.meta.depth_m;

  // Electrodes are checked before any work: EMG without positions is an error, not a skip.
  std::vector<neuromech::Electrode> electrodes;
  if (in.emg) {
    apply_electrode_map(*in.emg, config);
    electrodes = neuromech::electrodes_from_recording(*in.emg, in.meta, source);
  }
  watch.lap("read");

  const fs::path staging = staging_directory(out_dir);
  StagingGuard guard(staging);
  fs::create_directories(staging / "figures");
  fs::create_directories(staging / "tables");
  fs::copy_file(trial, staging / "results.h5");
  core::Hdf5File out(staging / "results.h5", core::Hdf5File::Mode::read_write);

  // ---- tracking
  if (!in.tracks && in.xray) {
    fs::path video = in.xray->source_path;
    if (video.is_relative()) video = trial.parent_path() / video;
    if (in.xray->source_path.empty() || !fs::exists(video)) {
      skip("tracking: the trial has no /tracking/markers and its video (" +
           (in.xray->source_path.empty() ? std::string("none named") : video.string()) +
           ") is absent");
    } else if (!(in.xray->fps > 0) || !(in.xray->px_per_m > 0)) {
      skip("tracking: /xray lacks fps or px_per_m");
    } else {
      tracking::VideoReader reader(video);
      const auto result = tracking::track_video(reader, config.tracking);
      in.tracks = tracking::to_lab_frame(result.tracks, in.xray->fps, in.xray->px_per_m);
      core::write_tracks(out, *in.tracks);
      core::write_settings(out, "/tracking/settings", config.tracking);
      out.write_attribute(tp::kTracking, "detected_fraction", result.detected_fraction);
    }
  } else if (!in.tracks) {
    skip("tracking: the trial has neither /tracking/markers nor /xray");
  }
  watch.lap("tracking");

  // ---- kinematics: wave fit and curvature
  std::optional<core::WaveParameters> wave;
  std::optional<core::Field> curvature;
  double heading_rad = 0.0;
  if (in.tracks) {
    const auto fit = tracking::fit_wave(*in.tracks, config.wave_fit, source);
    if (!fit.ok()) core::log().warn("{}: wave fit: {}", source, fit.message);
    tracking::write_wave_fit(out, fit, config.wave_fit);
    wave = fit.wave;
    heading_rad = fit.heading_rad;
    tracking::CurvatureOptions options = config.curvature;
    if (options.positions_s_m.empty() && std::isfinite(in.meta.body_length_m)) {
      const int n = config.analysis.curvature_positions;
      for (int j = 0; j < n; ++j)
        options.positions_s_m.push_back(in.meta.body_length_m * j / (n - 1));
    }
    curvature = tracking::spline_curvature(*in.tracks, options);
    tracking::write_curvature(out, *curvature, tracking::segment_angles(*in.tracks));
  } else if (stored_wave) {
    wave = stored_wave;
    curvature = stored_curvature;
  } else {
    skip("kinematics: no marker tracks to fit");
  }
  watch.lap("wave fit + curvature");

  // ---- EMG bursts
  core::BurstTable bursts;
  std::vector<double> rest_intensity;
  if (in.emg) {
    const auto analysis = emg::analyze_emg(*in.emg, config.emg);
    bursts = analysis.bursts();
    for (const auto& c : analysis.channels) rest_intensity.push_back(c.rest_intensity);
    core::write_vector(out, "/emg/rest_intensity", rest_intensity, in.emg->units);
    core::write_settings(out, "/emg/settings", config.emg);
    double sum = 0.0;
    int n = 0;
    for (const auto& b : bursts) {
      if (std::isfinite(b.normalized_intensity)) {
        sum += b.normalized_intensity;
        ++n;
      }
    }
    if (n > 0) outcome.mean_normalized_intensity = sum / n;
  } else {
    skip("emg: the trial has no /emg/raw");
  }
  watch.lap("emg bursts");

  // ---- measured phase lags
  std::vector<neuromech::ElectrodeLags> measured;
  std::optional<neuromech::WaveSpeeds> speeds;
  double period = kNaN;
  if (wave && curvature) {
    period = neuromech::period_from_wave(*wave);
    outcome.f_hz = wave->f_hz.value;
    outcome.v_x_m_s = wave->v_x_m_s.value;
    outcome.eta = wave->eta.value;
    outcome.lambda_m = wave->lambda_m.value;
  }
  if (in.emg && wave && curvature) {
    const auto cycles = neuromech::cut_cycles(*wave, *curvature);
    neuromech::assign_cycles(bursts, cycles);
    measured =
        neuromech::measure_phase_lags(*curvature, period, electrodes, bursts, cycles, config.phase);
    try {
      speeds = neuromech::estimate_wave_speeds(measured, period);
    } catch (const core::SolveError& error) {
      skip(std::string("wave speeds: ") + error.what());
    }
  } else if (!in.emg) {
    skip("comparison: no EMG in the trial (kinematics only)");
  } else {
    skip("comparison: no kinematics to compare the EMG with");
  }
  if (in.emg) core::write_bursts(out, bursts);
  watch.lap("phase lags");

  // ---- RFT prediction
  std::optional<rft::Propulsion> propulsion;
  std::vector<neuromech::ElectrodeLags> predicted, curve;
  std::optional<rft::Sweep> sweep;
  if (!config.analysis.rft) {
    skip("rft: disabled by analysis.rft = false");
  } else if (!wave || !std::isfinite(wave->a_over_lambda.value)) {
    skip("rft: no fitted wave to drive the model");
  } else if (!std::isfinite(in.meta.body_length_m) || !std::isfinite(in.meta.svl_m)) {
    skip("rft: body length or SVL unknown (set /meta or [analysis] body_length_m, svl_m)");
  } else {
    rft::Medium medium = config.analysis.medium_file.empty()
                             ? rft::placeholder_medium()
                             : rft::load_medium(config.analysis.medium_file);
    if (std::isfinite(in.meta.depth_m) && medium.granular()) medium.depth_m = in.meta.depth_m;
    rft::Body body = config.body;
    body.length_m = in.meta.body_length_m;
    rft::WaveSpec spec;
    spec.a_over_lambda = wave->a_over_lambda.value;
    spec.f_hz = wave->f_hz.value;
    // ξ from the fitted λ: L = ξ Λ_s with Λ_s the arc length of one wavelength at this A/λ.
    const core::BodyWave unit(body.length_m, spec.a_over_lambda, 1.0, spec.f_hz);
    spec.xi = body.length_m / (wave->lambda_m.value * unit.arc_per_wavelength());
    if (!std::isfinite(spec.xi) || spec.xi <= 0) spec.xi = 1.0;
    rft::PropulsionOptions options = config.rft;
    options.svl_over_length = in.meta.svl_m / in.meta.body_length_m;
    propulsion = rft::solve_propulsion(medium, body, spec, options);
    if (propulsion->termination != rft::Termination::converged) {
      skip("rft: " + propulsion->message);
      propulsion.reset();
    } else {
      const core::BodyWave model(body.length_m, spec.a_over_lambda, spec.xi, spec.f_hz);
      const auto model_curvature = neuromech::model_curvature_field(
          model, propulsion->torque.times_s, propulsion->torque.positions_s_m);
      const double model_period = 1.0 / spec.f_hz;
      predicted = neuromech::predict_phase_lags(propulsion->torque, model_curvature, model_period,
                                                electrodes, config.phase);
      std::vector<neuromech::Electrode> along;
      const int n = config.analysis.rft_curve_positions;
      const auto side = electrodes.empty() ? core::Side::left : electrodes.front().side;
      for (int j = 0; j < n; ++j) {
        const double s = body.length_m * (0.05 + 0.9 * j / std::max(1, n - 1));
        along.push_back({-1 - j, "", s / in.meta.svl_m, s, side});
      }
      curve = neuromech::predict_phase_lags(propulsion->torque, model_curvature, model_period,
                                            along, config.phase);
      const std::string group = "/model/rft";
      out.ensure_group(group);
      out.write_attribute(group, "eta", propulsion->eta);
      out.write_attribute(group, "speed_bl_per_cycle", propulsion->speed_bl_per_cycle);
      out.write_attribute(group, "medium", medium.name);
      out.write_attribute(group, "medium_source", medium.source);
      out.write_attribute(group, "xi", spec.xi);
      core::write_field(out, group, propulsion->torque);
      core::write_settings(out, group + "/settings", options);
      if (config.analysis.sweep) {
        sweep = rft::run_sweep(medium, body, spec, options, rft::SweepParameter::a_over_lambda,
                               config.analysis.sweep_from, config.analysis.sweep_to,
                               config.analysis.sweep_steps);
      }
    }
  }
  if (config.analysis.dem) skip("dem: DEM predictions are not wired into analyze yet");
  watch.lap("rft model");

  // ---- comparison
  const auto table =
      neuromech::comparison_table(measured, predicted.empty() ? nullptr : &predicted);
  outcome.table = table;
  if (!measured.empty()) {
    core::write_phase_lags(out, table);
    std::vector<double> residuals;
    for (const auto& row : table) residuals.push_back(neuromech::residual_rft(row).value_or(kNaN));
    core::write_vector(out, "/comparison/residual_rft", residuals, "cycles");
    if (speeds) {
      out.write_attribute(tp::kComparison, "v_emg_m_s", speeds->emg.speed_m_s.value);
      out.write_attribute(tp::kComparison, "v_curvature_m_s", speeds->curvature.speed_m_s.value);
      out.write_attribute(tp::kComparison, "v_emg_over_v_curvature", speeds->ratio.value);
    }
    core::write_settings(out, "/comparison/settings", config.phase);
  }
  out.flush();
  watch.lap("comparison");

  // ---- figures, tables, report
  const fs::path figures = staging / "figures";
  std::vector<report::FigureFiles> rendered;
  auto render = [&](const report::Figure& figure) {
    auto files = report::render_figure(figures, figure, config.figures);
    if (!files.rendered) core::log().warn("figure {}: {}", figure.name, files.message);
    rendered.push_back(files);
  };
  if (!measured.empty()) {
    report::Figure figure;
    figure.name = "phase_lag_vs_position";
    report::Panel panel;
    panel.title = "Neuromechanical phase lag along the body";
    panel.x_label = "electrode position s (SVL)";
    panel.y_label = kLagAxis;
    auto m = series("measured mean ± SD", report::SeriesStyle::errorbars, "#1b5e9e");
    for (const auto& row : table) {
      if (row.n_cycles == 0) continue;
      m.x.push_back(row.s_svl);
      m.y.push_back(row.measured_mean);
      m.y_error.push_back(std::isfinite(row.measured_sd) ? row.measured_sd : 0.0);
      m.labels.push_back(fmt::format("n={}", row.n_cycles));
    }
    panel.series.push_back(m);
    if (!curve.empty()) {
      auto r = series("RFT prediction", report::SeriesStyle::lines, "#c0392b");
      for (const auto& c : curve) {
        if (c.onset_lag.n == 0) continue;
        r.x.push_back(c.electrode.s_svl);
        r.y.push_back(c.onset_lag.mean);
      }
      panel.series.push_back(r);
    }
    panel.y_range = std::make_pair(-0.5, 0.5);
    figure.panels = {panel};
    render(figure);
  }
  if (speeds) {
    report::Figure figure;
    figure.name = "onset_time_vs_position";
    report::Panel panel;
    panel.title = fmt::format("Activation and curvature waves: v_EMG / v_curvature = {:.2f}",
                              speeds->ratio.value);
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
      const double s0 = fit.electrode_positions_s_m.front(),
                   s1 = fit.electrode_positions_s_m.back();
      for (double s : {s0, s1}) {
        line.x.push_back(s * 1e3);
        line.y.push_back(fit.intercept_s.value + fit.slope_s_per_m.value * s);
      }
      panel.series.push_back(points);
      panel.series.push_back(line);
    };
    add(speeds->emg, "EMG onsets", "#1b5e9e");
    add(speeds->curvature, "maximal convexity", "#2e8b57");
    figure.panels = {panel};
    render(figure);
  }
  if (in.emg && curvature && !electrodes.empty()) {
    report::Figure figure;
    figure.name = "emg_bursts_curvature";
    for (const auto& e : electrodes) {
      report::Panel panel;
      panel.title = fmt::format("{} at {:.2f} SVL ({} side)", e.name, e.s_svl, side_name(e.side));
      panel.x_label = "time (s)";
      panel.y_label = fmt::format("EMG ({})", in.emg->units);
      panel.y2_label = "curvature kappa (1/m)";
      auto trace = series("", report::SeriesStyle::lines, "#555555");
      trace.line_width = 0.6;
      // Min/max decimation keeps every peak visible at ≤ 4000 points.
      const int samples = in.emg->sample_count();
      const int bin = std::max(1, samples / 2000);
      for (int start = 0; start < samples; start += bin) {
        double lo = 1e300, hi = -1e300;
        int ilo = start, ihi = start;
        for (int i = start; i < std::min(samples, start + bin); ++i) {
          const double v = in.emg->samples(e.channel, i);
          if (v < lo) {
            lo = v;
            ilo = i;
          }
          if (v > hi) {
            hi = v;
            ihi = i;
          }
        }
        for (int i : {std::min(ilo, ihi), std::max(ilo, ihi)}) {
          trace.x.push_back(in.emg->time_offset_s + i / in.emg->fs_hz);
          trace.y.push_back(in.emg->samples(e.channel, i));
        }
      }
      panel.series.push_back(trace);
      try {
        const auto column = neuromech::field_at_position(*curvature, e.s_m);
        auto k = series("kappa at the electrode", report::SeriesStyle::lines, "#c0392b");
        k.second_axis = true;
        k.x = curvature->times_s;
        k.y = column;
        panel.series.push_back(k);
      } catch (const core::InputError&) {
        panel.notes.push_back("electrode outside the curvature field");
      }
      for (const auto& b : bursts) {
        if (b.channel == e.channel) panel.shades.push_back({b.onset_s, b.offset_s, "#f4c7a1"});
      }
      panel.notes.push_back("shaded: detected bursts; " + std::string(core::kCurvatureSign));
      panel.key = false;
      figure.panels.push_back(panel);
    }
    figure.height_px = 360;
    render(figure);
  }
  std::optional<core::Field> lateral;
  if (in.tracks) {
    lateral =
        neuromech::lateral_displacement_field(*in.tracks, heading_rad,
                                              config.curvature.marker_positions_s_m.empty()
                                                  ? 0.0
                                                  : config.curvature.marker_positions_s_m.front());
    for (Eigen::Index k = 0; k < lateral->values.size(); ++k) lateral->values.data()[k] *= 1e3;
    lateral->units = "mm";
    report::Figure figure;
    figure.name = "lateral_displacement_space_time";
    figure.heatmap = report::Heatmap{&*lateral, "Lateral displacement of the markers", "time (s)",
                                     "s along the markers (mm)",
                                     "lateral displacement (mm), + to the animal's left"};
    render(figure);
  }
  if (curvature) {
    report::Figure figure;
    figure.name = "curvature_space_time";
    figure.heatmap = report::Heatmap{&*curvature, "Curvature kappa(s,t)", "time (s)",
                                     "s from snout (mm)", "kappa (1/m)"};
    render(figure);
  }
  if (propulsion) {
    report::Figure figure;
    figure.name = "torque_space_time";
    figure.heatmap =
        report::Heatmap{&propulsion->torque, "RFT internal torque tau(s,t), one cycle",
                        "time in the model cycle (s)", "s from snout (mm)", "tau (N m)"};
    render(figure);
  }
  if (sweep) {
    report::Figure figure;
    figure.name = "eta_speed_vs_a_over_lambda";
    report::Panel eta_panel, speed_panel;
    eta_panel.title = "Wave efficiency eta (RFT) and this trial";
    eta_panel.x_label = "A / lambda";
    eta_panel.y_label = "eta = v_x / v_w";
    speed_panel.title = "Forward speed (RFT) and this trial";
    speed_panel.x_label = "A / lambda";
    speed_panel.y_label = "speed (body lengths per cycle)";
    auto eta_curve = series("RFT", report::SeriesStyle::linespoints, "#c0392b");
    auto speed_curve = series("RFT", report::SeriesStyle::linespoints, "#c0392b");
    for (const auto& row : sweep->rows) {
      if (!row.eta) continue;
      eta_curve.x.push_back(row.value);
      eta_curve.y.push_back(*row.eta);
      speed_curve.x.push_back(row.value);
      speed_curve.y.push_back(row.speed_bl_per_cycle.value_or(kNaN));
    }
    auto eta_point = series("this trial", report::SeriesStyle::errorbars, "#1b5e9e");
    eta_point.x = {wave->a_over_lambda.value};
    eta_point.y = {wave->eta.value};
    eta_point.y_error = {std::isfinite(wave->eta.se) ? wave->eta.se : 0.0};
    auto speed_point = series("this trial", report::SeriesStyle::points, "#1b5e9e");
    speed_point.x = {wave->a_over_lambda.value};
    speed_point.y = {wave->v_x_m_s.value / (wave->f_hz.value * in.meta.body_length_m)};
    eta_panel.series = {eta_curve, eta_point};
    speed_panel.series = {speed_curve, speed_point};
    figure.panels = {eta_panel, speed_panel};
    figure.height_px = 480;
    render(figure);
  }
  watch.lap("figures");

  // Tables.
  const fs::path tables = staging / "tables";
  std::vector<std::pair<std::string, std::string>> table_files;  // caption, relative path
  if (wave) {
    report::CsvTable csv{{"parameter", "value", "se", "units"}, {}};
    auto add = [&](const char* name, const core::Estimate& e, const char* units) {
      csv.rows.push_back({name, report::cell(e.value), report::cell(e.se), units});
    };
    add("A", wave->amplitude_m, "m");
    add("lambda", wave->lambda_m, "m");
    add("f", wave->f_hz, "Hz");
    add("v_w", wave->v_w_m_s, "m/s");
    add("v_x", wave->v_x_m_s, "m/s");
    add("eta", wave->eta, "1");
    add("A_over_lambda", wave->a_over_lambda, "1");
    csv.rows.push_back({"r2", report::cell(wave->r2), "", "1"});
    report::write_csv(tables / "kinematics.csv", csv);
    table_files.push_back({"Kinematics", "tables/kinematics.csv"});
  }
  if (in.emg) {
    report::CsvTable csv{{"channel", "cycle", "onset_s", "offset_s", "duration_s", "area",
                          "intensity", "normalized_intensity", "open"},
                         {}};
    for (const auto& b : bursts) {
      csv.rows.push_back(
          {in.emg->channels[std::size_t(b.channel)].name, b.cycle ? std::to_string(*b.cycle) : "",
           report::cell(b.onset_s, 9), report::cell(b.offset_s, 9), report::cell(b.duration_s),
           report::cell(b.area), report::cell(b.intensity), report::cell(b.normalized_intensity),
           b.open || b.open_onset ? "1" : "0"});
    }
    report::write_csv(tables / "bursts.csv", csv);
    table_files.push_back({"Bursts", "tables/bursts.csv"});
  }
  report::HtmlTable comparison_html{
      "Measured versus predicted phase lag (cycles)",
      {"electrode", "s (SVL)", "side", "n cycles", "measured mean", "measured SD", "measured (deg)",
       "RFT predicted", "residual (measured - RFT)"},
      {},
      "tables/comparison.csv"};
  if (!measured.empty()) {
    report::CsvTable csv{
        {"channel", "s_svl", "s_m", "side", "n_cycles", "measured_lag_mean", "measured_lag_sd",
         "measured_lag_deg", "offset_lag_mean", "predicted_lag_rft", "residual_rft"},
        {}};
    report::CsvTable cycles_csv{{"channel", "s_svl", "cycle", "onset_s", "t_max_convex_s",
                                 "lag_cycles", "offset_lag_cycles"},
                                {}};
    for (std::size_t e = 0; e < measured.size(); ++e) {
      const auto& m = measured[e];
      const auto& row = table[e];
      const auto residual = neuromech::residual_rft(row);
      csv.rows.push_back(
          {m.electrode.name, report::cell(row.s_svl), report::cell(row.s_m), side_name(row.side),
           std::to_string(row.n_cycles), report::cell(row.measured_mean),
           report::cell(row.measured_sd), report::cell(core::cycles_to_degrees(row.measured_mean)),
           report::cell(m.offset_lag.mean), report::cell(row.predicted_rft.value_or(kNaN)),
           report::cell(residual.value_or(kNaN))});
      comparison_html.rows.push_back({m.electrode.name, report::cell(row.s_svl, 3),
                                      side_name(row.side), std::to_string(row.n_cycles),
                                      report::cell(row.measured_mean, 3),
                                      report::cell(row.measured_sd, 2),
                                      report::cell(core::cycles_to_degrees(row.measured_mean), 3),
                                      row.predicted_rft ? report::cell(*row.predicted_rft, 3) : "-",
                                      residual ? report::cell(*residual, 3) : "-"});
      for (const auto& c : m.cycles) {
        cycles_csv.rows.push_back(
            {m.electrode.name, report::cell(row.s_svl), c.cycle ? std::to_string(*c.cycle) : "",
             report::cell(c.onset_s, 9), report::cell(c.t_max_convex_s, 9),
             report::cell(c.lag_cycles), report::cell(c.offset_lag_cycles.value_or(kNaN))});
      }
    }
    report::write_csv(tables / "comparison.csv", csv);
    report::write_csv(tables / "cycles.csv", cycles_csv);
    table_files.push_back({"Comparison", "tables/comparison.csv"});
    table_files.push_back({"Lags per cycle", "tables/cycles.csv"});
  }
  watch.lap("tables");

  // ---- summary JSON
  nlohmann::json kinematics = nlohmann::json::object();
  if (wave) {
    // The same keys as `scincus wave --json`.
    kinematics = {{"A_mm", number_or_null(wave->amplitude_m.value * 1e3)},
                  {"lambda_mm", number_or_null(wave->lambda_m.value * 1e3)},
                  {"f_hz", number_or_null(wave->f_hz.value)},
                  {"v_w_mm_s", number_or_null(wave->v_w_m_s.value * 1e3)},
                  {"v_x_mm_s", number_or_null(wave->v_x_m_s.value * 1e3)},
                  {"eta", number_or_null(wave->eta.value)},
                  {"a_over_lambda", number_or_null(wave->a_over_lambda.value)},
                  {"r2", number_or_null(wave->r2)},
                  {"A_mm_se", number_or_null(wave->amplitude_m.se * 1e3)},
                  {"lambda_mm_se", number_or_null(wave->lambda_m.se * 1e3)},
                  {"f_hz_se", number_or_null(wave->f_hz.se)},
                  {"eta_se", number_or_null(wave->eta.se)},
                  {"frames", wave->frames},
                  {"markers", wave->markers}};
  }
  nlohmann::json electrode_json = nlohmann::json::array();
  for (std::size_t e = 0; e < measured.size(); ++e) {
    const auto& row = table[e];
    electrode_json.push_back(
        {{"channel", measured[e].electrode.name},
         {"s_svl", row.s_svl},
         {"side", side_name(row.side)},
         {"n_cycles", row.n_cycles},
         {"measured_lag_mean", number_or_null(row.measured_mean)},
         {"measured_lag_sd", number_or_null(row.measured_sd)},
         {"predicted_lag_rft",
          row.predicted_rft ? nlohmann::json(*row.predicted_rft) : nlohmann::json()},
         {"note", measured[e].note}});
  }
  outcome.summary["trial"] = source;
  outcome.summary["kinematics"] = kinematics;
  outcome.summary["electrodes"] = electrode_json;
  outcome.summary["v_emg_m_s"] =
      speeds ? number_or_null(speeds->emg.speed_m_s.value) : nlohmann::json();
  outcome.summary["v_curvature_m_s"] =
      speeds ? number_or_null(speeds->curvature.speed_m_s.value) : nlohmann::json();
  outcome.summary["v_emg_over_v_curvature"] =
      speeds ? number_or_null(speeds->ratio.value) : nlohmann::json();
  if (propulsion) {
    outcome.summary["rft"] = {{"eta", propulsion->eta},
                              {"speed_bl_per_cycle", propulsion->speed_bl_per_cycle}};
  }
  outcome.summary["skipped"] = outcome.skipped;

  // ---- HTML
  report::HtmlReport html;
  html.title = "scincus analysis: " + trial.filename().string();
  html.summary = {
      fmt::format("animal {}, trial {}, medium {}", in.meta.animal.empty() ? "-" : in.meta.animal,
                  in.meta.trial.empty() ? "-" : in.meta.trial,
                  in.meta.medium.empty() ? "-" : in.meta.medium),
      "Sign convention: " + std::string(core::kCurvatureSign) +
          ". Phase lag = (t_onset - t_max_convex) / T in cycles, wrapped to (-0.5, 0.5]."};
  for (const auto& why : outcome.skipped) html.summary.push_back("Skipped: " + why);
  auto figure_entry = [&](const std::string& name, const std::string& caption) {
    for (const auto& f : rendered) {
      if (f.name != name) continue;
      report::HtmlFigure entry{f.rendered ? "figures/" + name + ".png" : "",
                               f.rendered ? "figures/" + name + ".svg" : "",
                               "figures/" + name + ".gp", caption};
      if (!f.rendered) entry.caption += " (not rendered: " + f.message + ")";
      return std::optional<report::HtmlFigure>(entry);
    }
    return std::optional<report::HtmlFigure>();
  };
  {
    report::HtmlSection section;
    section.title = "Kinematics";
    if (wave) {
      report::HtmlTable t{"Travelling-wave fit (estimate ± standard error)",
                          {"parameter", "value", "SE", "units"},
                          {},
                          "tables/kinematics.csv"};
      auto row = [&](const char* name, const core::Estimate& e, double scale, const char* units) {
        t.rows.push_back(
            {name, report::cell(e.value * scale, 4), report::cell(e.se * scale, 2), units});
      };
      row("A", wave->amplitude_m, 1e3, "mm");
      row("lambda", wave->lambda_m, 1e3, "mm");
      row("f", wave->f_hz, 1, "Hz");
      row("v_w", wave->v_w_m_s, 1e3, "mm/s");
      row("v_x", wave->v_x_m_s, 1e3, "mm/s");
      row("eta", wave->eta, 1, "");
      row("A / lambda", wave->a_over_lambda, 1, "");
      t.rows.push_back({"R²", report::cell(wave->r2, 4), "", ""});
      section.tables.push_back(t);
    } else {
      section.paragraphs.push_back("No kinematics: " +
                                   (outcome.skipped.empty() ? "" : outcome.skipped.front()));
    }
    for (auto [name, caption] : {std::pair{"lateral_displacement_space_time",
                                           "Lateral displacement of the markers over time"},
                                 std::pair{"curvature_space_time", "Curvature kappa(s,t)"}}) {
      if (auto f = figure_entry(name, caption)) section.figures.push_back(*f);
    }
    html.sections.push_back(section);
  }
  if (in.emg) {
    report::HtmlSection section;
    section.title = "Muscle activity";
    report::HtmlTable t{
        "Bursts per channel",
        {"channel", "s (SVL)", "side", "bursts", "mean duration (ms)", "mean normalized intensity"},
        {},
        "tables/bursts.csv"};
    for (const auto& e : electrodes) {
      int n = 0;
      double duration = 0.0, intensity = 0.0;
      int n_intensity = 0;
      for (const auto& b : bursts) {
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
    if (!measured.empty()) {
      section.tables.push_back(comparison_html);
      if (speeds) {
        section.paragraphs.push_back(fmt::format(
            "v_EMG = {:.4g} ± {:.2g} m/s, v_curvature = {:.4g} ± {:.2g} m/s, v_EMG / v_curvature = "
            "{:.3f} ± {:.2f}.",
            speeds->emg.speed_m_s.value, speeds->emg.speed_m_s.se,
            speeds->curvature.speed_m_s.value, speeds->curvature.speed_m_s.se, speeds->ratio.value,
            speeds->ratio.se));
      }
      if (propulsion) {
        section.paragraphs.push_back(
            fmt::format("RFT: eta = {:.3f}, speed = {:.3f} body lengths per cycle ({}).",
                        propulsion->eta, propulsion->speed_bl_per_cycle, propulsion->message));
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
                    "eta and speed versus A/lambda (RFT) with this trial's point"}}) {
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
  report::write_html(staging / "index.html", html);
  watch.lap("report");
  // Written after the last lap so the file lists every step (the HTML lists all but "report").
  {
    report::CsvTable csv{{"step", "seconds"}, {}};
    for (const auto& step : outcome.timings)
      csv.rows.push_back({step.step, report::cell(step.seconds)});
    report::write_csv(tables / "timings.csv", csv);
  }
  nlohmann::json timing_json = nlohmann::json::object();
  for (const auto& step : outcome.timings) timing_json[step.step] = step.seconds;
  outcome.summary["timings_s"] = timing_json;
  core::write_settings(out, "/analysis/settings", config.analysis);
  out.write_attribute("/analysis", "summary", outcome.summary.dump());
  out.flush();
  {
    core::Hdf5File closing = std::move(out);  // closes the file before the rename
  }
  commit_directory(staging, out_dir);
  guard.release();
  return outcome;
}

}  // namespace scincus::apps
