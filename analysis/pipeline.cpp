#include "analysis/pipeline.hpp"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "analysis/trial_analysis.hpp"
#include "core/atomic_directory.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/settings.hpp"
#include "core/trial_file.hpp"
#include "dem/shipped_scenes.hpp"
#include "report/csv.hpp"

namespace scincus::analysis {
namespace fs = std::filesystem;
namespace tp = core::trial_paths;

namespace {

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

}  // namespace

// ------------------------------------------------------------------------------------- analysis

namespace {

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

// Reads what the trial holds (read-only) and applies the configuration's overrides and electrode
// map. Electrodes are checked before any work: EMG without positions is an error, not a skip.
void read_inputs(TrialAnalysis& a, const AnalysisConfig& config) {
  const auto& trial = a.trial;
  auto& in = a.in;
  {
    const core::Hdf5File file = core::open_trial(trial);
    core::check_trial_schema(file);
    if (file.exists(tp::kMeta)) in.meta = core::read_meta(file);
    if (file.exists(tp::kXray)) in.xray = core::read_xray(file);
    if (file.exists(tp::kMarkers)) in.tracks = core::read_tracks(file);
    if (file.exists(tp::kEmgRaw)) in.emg = core::read_emg(file);
    if (file.has_attribute(tp::kKinematics, "f_hz") && file.exists(tp::kCurvature)) {
      a.stored_wave = core::read_wave(file);
      a.stored_curvature = core::read_field(file, tp::kKinematics, "curvature");
    }
  }
  if (std::isfinite(config.analysis.svl_m)) in.meta.svl_m = config.analysis.svl_m;
  if (std::isfinite(config.analysis.body_length_m))
    in.meta.body_length_m = config.analysis.body_length_m;
  if (std::isfinite(config.analysis.depth_m)) in.meta.depth_m = config.analysis.depth_m;
  if (in.emg) {
    apply_electrode_map(*in.emg, config);
    a.electrodes = neuromech::electrodes_from_recording(*in.emg, in.meta, a.source);
  }
}

}  // namespace

AnalysisOutcome analyze_trial(const fs::path& trial, const AnalysisConfig& config,
                              const fs::path& out_dir, const std::vector<fs::path>& inputs) {
  AnalysisOutcome outcome;
  outcome.out_dir = out_dir;
  Stopwatch watch(outcome.timings);
  TrialAnalysis a;
  a.trial = trial;
  a.source = trial.string();
  read_inputs(a, config);
  // The report folder may not hold any input: the trial, its video, the configuration, the DEM
  // scene file and bed.
  std::vector<fs::path> protected_inputs = inputs;
  protected_inputs.push_back(trial);
  if (!config.source.empty()) protected_inputs.push_back(config.source);
  if (config.analysis.dem) {
    const auto& scene = config.analysis.dem_scene;
    if (!scene.empty() && !dem::is_shipped_scene(scene)) protected_inputs.push_back(scene);
    if (!config.analysis.dem_bed.empty()) protected_inputs.push_back(config.analysis.dem_bed);
  }
  if (a.in.xray && !a.in.xray->source_path.empty()) {
    fs::path video =
        a.in.xray->source_path;  // relative to the trial's folder, as tracking reads it
    if (video.is_relative()) video = trial.parent_path() / video;
    protected_inputs.push_back(video);
  }
  core::AtomicDirectory folder(out_dir, protected_inputs);
  const fs::path& staging = folder.staging();
  outcome.animal = a.in.meta.animal.empty() ? trial.stem().string() : a.in.meta.animal;
  outcome.trial = a.in.meta.trial.empty() ? trial.stem().string() : a.in.meta.trial;
  if (std::isfinite(a.in.meta.depth_m)) outcome.depth_m = a.in.meta.depth_m;
  watch.lap("read");

  fs::create_directories(staging / "figures");
  fs::create_directories(staging / "tables");
  fs::copy_file(trial, staging / "results.h5");
  core::Hdf5File out(staging / "results.h5", core::Hdf5File::Mode::read_write);

  AnalysisSteps steps{a,
                      config,
                      out,
                      outcome,
                      [&](const std::string& why) {
                        outcome.skipped.push_back(why);
                        core::log().info("{}: skipped {}", a.source, why);
                      },
                      [&](const std::string& what) {
                        outcome.warnings.push_back(what);
                        core::log().warn("{}: {}", a.source, what);
                      }};
  steps.track_markers();
  watch.lap("tracking");
  steps.fit_kinematics();
  watch.lap("wave fit + curvature");
  steps.detect_bursts();
  watch.lap("emg bursts");
  steps.measure_phase_lags();
  watch.lap("phase lags");
  steps.predict_with_rft();
  watch.lap("rft model");
  steps.predict_with_dem_model();
  watch.lap("dem model");
  steps.compare();
  watch.lap("comparison");

  const auto rendered = render_analysis_figures(a, config, staging / "figures");
  watch.lap("figures");
  const report::HtmlTable comparison = write_analysis_tables(a, staging / "tables");
  watch.lap("tables");
  outcome.summary = analysis_summary(a, outcome);
  write_analysis_html(a, config, outcome, rendered, comparison, staging / "index.html");
  watch.lap("report");
  // Written after the last lap so the file lists every step (the HTML lists all but "report").
  {
    report::CsvTable csv{{"step", "seconds"}, {}};
    for (const auto& step : outcome.timings)
      csv.rows.push_back({step.step, report::cell(step.seconds)});
    report::write_csv(staging / "tables" / "timings.csv", csv);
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
  folder.commit();
  return outcome;
}

}  // namespace scincus::analysis
