#pragma once
// The state of one `scincus analyze` run as it moves through its steps, and the steps themselves
// (analysis/steps.cpp), the figures (analysis/figures.cpp) and the tables, summary and
// HTML (analysis/report.cpp). Internal to analysis/: analyze_trial (analysis/pipeline.cpp)
// runs them in order.
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/dem_prediction.hpp"
#include "analysis/pipeline.hpp"
#include "core/burst.hpp"
#include "core/field.hpp"
#include "core/hdf5_file.hpp"
#include "core/marker_tracks.hpp"
#include "core/phase_lag.hpp"
#include "core/signal.hpp"
#include "core/trial_meta.hpp"
#include "core/wave.hpp"
#include "emg/hum.hpp"
#include "neuromech/phase_lags.hpp"
#include "neuromech/wave_speeds.hpp"
#include "report/gnuplot.hpp"
#include "report/html.hpp"
#include "rft_model/self_propulsion.hpp"
#include "rft_model/sweep.hpp"
#include "tracking/curvature.hpp"
#include "tracking/field_of_view.hpp"

namespace scincus::analysis {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// What the trial file holds (read once, read-only).
struct TrialInputs {
  core::TrialMeta meta;
  std::optional<core::XrayInfo> xray;
  std::optional<core::MarkerTracks> tracks;
  std::optional<core::EmgRecording> emg;
};

// Everything a run has found so far; a step fills its part, absent optionals mean "not computed".
struct TrialAnalysis {
  std::filesystem::path trial;
  std::string source;  // trial path, for messages
  TrialInputs in;
  std::optional<core::WaveParameters> stored_wave;  // from an earlier `scincus wave`
  std::optional<core::Field> stored_curvature;
  std::vector<neuromech::Electrode> electrodes;
  std::optional<core::WaveParameters> wave;
  // /kinematics/curvature: the figures, the file and the times of maximal convexity.
  std::optional<core::Field> curvature;
  std::optional<tracking::RepresentationChoice> curvature_choice;  // representation = "auto"
  double heading_rad = 0.0;
  std::optional<tracking::FieldOfView> field;  // where tracking searched (video tracked here)
  cv::Mat first_frame;  // the first tracked frame of the video, for the field's figure
  std::vector<cv::Point2d> first_frame_markers;  // the tracks in that frame, px
  core::BurstTable bursts;
  std::vector<double> rest_intensity;
  std::vector<std::pair<std::string, emg::HumReport>> hum;  // per channel: mains hum examined
  std::vector<neuromech::ElectrodeLags> measured;
  std::optional<neuromech::WaveSpeeds> speeds;
  double period = kNaN;
  std::optional<rft::Propulsion> propulsion;
  std::string rft_medium;  // the medium the RFT prediction used (name and source)
  std::vector<neuromech::ElectrodeLags> predicted;  // RFT at the electrodes
  std::vector<neuromech::ElectrodeLags> curve;      // RFT along the body (the figure's line)
  std::optional<rft::Sweep> sweep;
  std::optional<DemPrediction> dem_model;
  core::PhaseLagTable table;
};

// The science steps, in the order analyze_trial runs them. Each reads what earlier steps left in
// `a`, writes its groups to `out`, and reports a step it cannot run through skip().
struct AnalysisSteps {
  TrialAnalysis& a;
  const AnalysisConfig& config;
  core::Hdf5File& out;
  AnalysisOutcome& outcome;
  std::function<void(const std::string&)> skip;
  std::function<void(const std::string&)> warn;

  void track_markers();           // video → marker tracks (when the trial has no tracks)
  void fit_kinematics();          // tracks → travelling-wave fit and curvature
  void detect_bursts();           // raw EMG → bursts
  void measure_phase_lags();      // bursts + curvature → measured lags and wave speeds
  void predict_with_rft();        // fitted wave → RFT torque → predicted lags (and the sweep)
  void predict_with_dem_model();  // fitted wave → DEM swimmer torque → predicted lags
  void compare();                 // the comparison table and its residuals

 private:
  void warn_about_clocks();  // the EMG and the video must share some time
};

std::string side_name(core::Side side);

// The figures of the report, rendered into `folder`.
std::vector<report::FigureFiles> render_analysis_figures(const TrialAnalysis& a,
                                                         const AnalysisConfig& config,
                                                         const std::filesystem::path& folder);

// tables/*.csv; returns the comparison table for the HTML report.
report::HtmlTable write_analysis_tables(const TrialAnalysis& a,
                                        const std::filesystem::path& folder);

// What `scincus analyze --json` prints (without the timings, added at the end of the run).
nlohmann::json analysis_summary(const TrialAnalysis& a, const AnalysisOutcome& outcome);

void write_analysis_html(const TrialAnalysis& a, const AnalysisConfig& config,
                         const AnalysisOutcome& outcome,
                         const std::vector<report::FigureFiles>& rendered,
                         const report::HtmlTable& comparison, const std::filesystem::path& path);

}  // namespace scincus::analysis
