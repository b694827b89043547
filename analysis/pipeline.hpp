#pragma once
// The steps of `scincus analyze` and `scincus batch`, in order, each calling one engine's library:
// tracking (video → marker tracks → wave fit → curvature), emg (raw → bursts), neuromech (measured
// phase lags, wave speeds), rft_model (torque → predicted lags), report (figures, tables, HTML).
// A step whose inputs the trial does not hold is skipped and listed in `skipped` with the reason.
// analysis/ is the one layer that may call every engine, so the orchestration lives here; the
// science stays in the engines, and apps/ only parses arguments and prints.
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/settings.hpp"  // core::Range
#include "emg/bursts.hpp"
#include "neuromech/phase_lags.hpp"
#include "report/gnuplot.hpp"
#include "rft_model/body.hpp"
#include "rft_model/self_propulsion.hpp"
#include "tracking/curvature.hpp"
#include "tracking/video_tracking.hpp"
#include "tracking/wave_fit.hpp"

namespace scincus::analysis {

// [analysis]: what to run and what the trial may lack.
struct AnalysisSettings {
  bool rft = true;   // predict phase lags from RFT
  bool dem = false;  // DEM predictions from a swimmer scene (dem_scene)
  // A swimmer scene TOML (relative paths from the configuration's folder) or a shipped scene's
  // name; empty: the shipped sandfish_reduced (25 000 grains of 3 mm glass, the 12 cm body).
  std::string dem_scene;
  std::string dem_bed;        // a prepared bed file for dem_scene; empty: the scene's, or cached
  bool dem_bed_cache = true;  // keep prepared beds (analysis::default_bed_cache_dir) for reuse
  // 1 by default: on a busy machine two threads wait at every barrier for a descheduled one
  // (docs/neuromech.md); 0 uses all cores. The result is the same for any number.
  int dem_threads = 1;
  double dem_cycles = 2.0;  // cycles simulated after the swimmer's amplitude ramp
  // RFT medium: a TOML file, or a shipped medium's name (glass_3mm_dem, placeholder); empty: the
  // default, glass_3mm_dem (calibrated from scincus's own DEM).
  std::string medium_file;
  double svl_m = std::numeric_limits<double>::quiet_NaN();          // overrides /meta@svl_m
  double body_length_m = std::numeric_limits<double>::quiet_NaN();  // overrides /meta
  double depth_m = std::numeric_limits<double>::quiet_NaN();        // overrides /meta@depth_m
  int curvature_positions = 41;  // body positions (uniform over L) where κ is evaluated
  bool sweep = true;             // η and speed versus A/λ (RFT) for the figure
  int sweep_steps = 9;
  double sweep_from = 0.05, sweep_to = 0.5;
  int rft_curve_positions = 25;  // positions of the predicted-lag curve along the body

  template <class V>
  void visit(V& v) {
    v("rft", rft, "predict phase lags from resistive force theory");
    v("dem", dem, "predict phase lags from a DEM swimmer (dem_scene)");
    v("dem_scene", dem_scene,
      "swimmer scene TOML or shipped scene for the DEM prediction (empty: sandfish_reduced)");
    v("dem_bed", dem_bed, "prepared bed file for dem_scene (empty: the scene's, or cached)");
    v("dem_bed_cache", dem_bed_cache,
      "keep prepared beds in $SCINCUS_CACHE_DIR, $XDG_CACHE_HOME/scincus or ~/.cache/scincus");
    v("dem_threads", dem_threads,
      "DEM threads (0: all cores, for an idle machine; results do not depend on it)",
      core::Range{0, 1024});
    // At least one: the torque is averaged over whole cycles (analysis::periodic_part).
    v("dem_cycles", dem_cycles, "cycles the DEM swimmer runs after its ramp", core::Range{1, 100});
    v("medium_file", medium_file,
      "RFT medium TOML or shipped name: glass_3mm_dem (default), placeholder");
    v("svl_m", svl_m, "snout-vent length, m (overrides the trial's /meta)");
    v("body_length_m", body_length_m, "body length, m (overrides the trial's /meta)");
    v("depth_m", depth_m, "burial depth, m (overrides the trial's /meta)");
    // Ranges: 10000 positions along a body is already far finer than any marker spacing; a
    // larger count only grows the curvature field (frames x positions) without adding information.
    v("curvature_positions", curvature_positions, "body positions where curvature is evaluated",
      core::Range{3, 10000});
    v("sweep", sweep, "run the RFT sweep of A/lambda for the eta and speed figure");
    v("sweep_steps", sweep_steps, "A/lambda values in the sweep", core::Range{2, 10000});
    v("sweep_from", sweep_from, "first A/lambda of the sweep");
    v("sweep_to", sweep_to, "last A/lambda of the sweep");
    v("rft_curve_positions", rft_curve_positions, "positions of the predicted-lag curve",
      core::Range{2, 10000});
  }
};

// One [[electrodes]] entry: the channel (by name, or 1-based index as text) and where it sits.
struct ElectrodeConfig {
  std::string channel;
  double s_svl = std::numeric_limits<double>::quiet_NaN();
  std::string side;
};

struct AnalysisConfig {
  std::string source;  // the file it was read from, for messages and the report
  AnalysisSettings analysis;
  std::vector<ElectrodeConfig> electrodes;
  tracking::VideoTrackingOptions tracking;
  tracking::WaveFitOptions wave_fit;
  tracking::CurvatureOptions curvature;
  emg::BurstOptions emg;
  neuromech::PhaseLagOptions phase;
  rft::Body body;
  rft::PropulsionOptions rft;
  report::RenderOptions figures;

  nlohmann::json to_json() const;  // "settings used"
};

// Reads an analysis TOML file: sections [analysis], [[electrodes]], [tracking], [wave_fit],
// [curvature], [emg], [phase], [body], [rft], [figures]. InputError naming file, key and line.
AnalysisConfig load_analysis_config(const std::filesystem::path& path);

// The checks load_analysis_config makes once the file is read, for a configuration changed after
// loading (the Python module's keyword settings): analysis.dem_scene is a shipped scene or exists,
// and so does analysis.dem_bed (relative paths are resolved against scene_folder; empty: the
// working folder), each section validates. InputError.
void check_analysis_config(AnalysisConfig& config, const std::filesystem::path& scene_folder = {});

// The checks an [[electrodes]] entry gets: a channel, s_svl a finite position >= 0, side left or
// right. InputError naming `file` and `field` (e.g. "electrodes[2]").
void check_electrode(const ElectrodeConfig& electrode, const std::string& file,
                     const std::string& field);

struct StepTiming {
  std::string step;
  double seconds = 0.0;
};

struct AnalysisOutcome {
  std::filesystem::path out_dir;
  nlohmann::json summary;  // what --json prints
  std::vector<std::string> skipped;
  // What ran but may mislead: a channel without bursts, an electrode that matched none, clocks that
  // do not overlap, missing marker body positions. In the JSON ("warnings") and the report.
  std::vector<std::string> warnings;
  std::vector<StepTiming> timings;
  // For pooling in batch.
  std::string animal, trial;
  core::PhaseLagTable table;
  std::optional<double> f_hz, v_x_m_s, eta, lambda_m, depth_m, mean_normalized_intensity;
};

// Analyzes one trial file into out_dir (results.h5, index.html, figures/, tables/) through a
// core::AtomicDirectory: out_dir must be new, empty or an earlier scincus report, and may not hold
// the trial, its video, the configuration or any of `inputs`; a failed run leaves no partial
// output and keeps an earlier one. The trial is opened read-only.
AnalysisOutcome analyze_trial(const std::filesystem::path& trial, const AnalysisConfig& config,
                              const std::filesystem::path& out_dir,
                              const std::vector<std::filesystem::path>& inputs = {});

// The pooled report of a batch (out_dir/index.html, figures/, tables/), atomically.
void write_pooled_report(const std::vector<AnalysisOutcome>& trials,
                         const std::vector<std::pair<std::string, std::string>>& failures,
                         const AnalysisConfig& config, const std::filesystem::path& out_dir);

}  // namespace scincus::analysis
