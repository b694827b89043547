// scincus analyze TRIAL.h5 | --video V --emg E --meta META.toml [--config ANALYSIS.toml] --out DIR
// [--json]: every step whose inputs the trial holds, then the report. Wiring only: the steps are
// in apps/analysis_pipeline.cpp, the science in the modules.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/analysis_pipeline.hpp"
#include "apps/cli_support.hpp"
#include "apps/commands.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/settings.hpp"
#include "core/trial_file.hpp"
#include "emg/readers.hpp"

namespace scincus::apps {
namespace {
namespace fs = std::filesystem;

struct AnalyzeArguments {
  std::string trial;
  std::string video, emg, meta;
  std::string config;
  std::string out;
  bool json = false;
};

// META.toml for --video/--emg: the trial metadata and the x-ray calibration.
struct MetaFile {
  std::string animal, trial, date, medium, notes;
  double svl_m = std::numeric_limits<double>::quiet_NaN();
  double body_length_m = std::numeric_limits<double>::quiet_NaN();
  double depth_m = std::numeric_limits<double>::quiet_NaN();
  double fps = 0.0;
  double px_per_mm = 0.0;
  double emg_fs_hz = 0.0;  // for EMG text files without a time column
  double emg_time_offset_s = 0.0;

  template <class V>
  void visit(V& v) {
    v("animal", animal, "animal id");
    v("trial", trial, "trial id");
    v("date", date, "recording date");
    v("medium", medium, "medium name");
    v("notes", notes, "free text");
    v("svl_m", svl_m, "snout-vent length, m");
    v("body_length_m", body_length_m, "body length, m");
    v("depth_m", depth_m, "burial depth, m");
    v("fps", fps, "x-ray frame rate, frames/s");
    v("px_per_mm", px_per_mm, "x-ray image scale, px/mm");
    v("emg_fs_hz", emg_fs_hz, "EMG sampling rate, Hz (text files without a time column)");
    v("emg_time_offset_s", emg_time_offset_s, "time of the first EMG sample on the video clock, s");
  }
};

// Builds a trial file from separate recordings (in a staging folder the caller removes).
fs::path assemble_trial(const AnalyzeArguments& args, const fs::path& folder) {
  if (args.meta.empty()) {
    throw core::InputError("", "--meta", "missing", "META.toml with --video/--emg");
  }
  MetaFile meta;
  core::load_settings(core::load_toml(args.meta), args.meta, "", meta);
  const fs::path trial = folder / "assembled.h5";
  core::TrialOutput output(trial, /*keep_existing=*/false);
  auto& file = output.file();
  core::TrialMeta m{meta.animal,        meta.trial,  meta.date,    meta.svl_m,
                    meta.body_length_m, meta.medium, meta.depth_m, meta.notes};
  core::write_meta(file, m);
  if (!args.video.empty()) {
    if (!(meta.fps > 0))
      throw core::InputError(args.meta, "fps", core::format_value(meta.fps), "positive");
    if (!(meta.px_per_mm > 0)) {
      throw core::InputError(args.meta, "px_per_mm", core::format_value(meta.px_per_mm),
                             "positive");
    }
    core::XrayInfo xray;
    xray.source_path = fs::absolute(args.video).string();
    xray.fps = meta.fps;
    xray.px_per_m = meta.px_per_mm * 1e3;
    core::write_xray(file, xray);
  }
  if (!args.emg.empty()) {
    auto read = emg::read_emg_file(
        args.emg, meta.emg_fs_hz > 0 ? std::optional<double>(meta.emg_fs_hz) : std::nullopt);
    read.recording.time_offset_s = meta.emg_time_offset_s;
    core::write_emg(file, read.recording);
  }
  output.commit();
  return trial;
}

void run_analyze(const AnalyzeArguments& args) {
  if (args.trial.empty() && args.video.empty() && args.emg.empty()) {
    throw core::InputError("", "TRIAL", "missing", "a trial file, or --video/--emg with --meta");
  }
  if (!args.trial.empty() && (!args.video.empty() || !args.emg.empty())) {
    throw core::InputError("", "TRIAL", args.trial, "either TRIAL.h5 or --video/--emg, not both");
  }
  AnalysisConfig config;
  if (!args.config.empty()) config = load_analysis_config(args.config);
  fs::path trial = args.trial;
  fs::path scratch;
  struct Cleanup {
    fs::path path;
    ~Cleanup() {
      std::error_code ec;
      if (!path.empty()) fs::remove_all(path, ec);
    }
  } cleanup;
  if (trial.empty()) {
    scratch = staging_directory(fs::path(args.out).parent_path() / ".assemble");
    cleanup.path = scratch;
    trial = assemble_trial(args, scratch);
  }
  const AnalysisOutcome outcome = analyze_trial(trial, config, args.out);
  if (args.json) {
    print_json(outcome.summary);
    return;
  }
  std::cout << fmt::format("{} -> {}\n", trial.string(), args.out);
  const auto& k = outcome.summary["kinematics"];
  if (!k.empty()) {
    auto value = [&](const char* key) {
      const auto& v = k[key];
      return v.is_number() ? v.get<double>() : std::nan("");
    };
    std::cout << fmt::format(
        "  kinematics: f = {:.4g} Hz, lambda = {:.4g} mm, A/lambda = {:.3f}, eta = {:.3f}\n",
        value("f_hz"), value("lambda_mm"), value("a_over_lambda"), value("eta"));
  }
  for (const auto& e : outcome.summary["electrodes"]) {
    const auto lag = e["measured_lag_mean"], sd = e["measured_lag_sd"],
               rft = e["predicted_lag_rft"];
    std::cout << fmt::format(
        "  {} at {:.2f} SVL ({}): lag {} ± {} cycles (n = {}), RFT {}\n",
        e["channel"].get<std::string>(), e["s_svl"].get<double>(), e["side"].get<std::string>(),
        lag.is_number() ? fmt::format("{:+.3f}", lag.get<double>()) : "-",
        sd.is_number() ? fmt::format("{:.3f}", sd.get<double>()) : "-", e["n_cycles"].get<int>(),
        rft.is_number() ? fmt::format("{:+.3f}", rft.get<double>()) : "-");
  }
  const auto ratio = outcome.summary["v_emg_over_v_curvature"];
  if (ratio.is_number())
    std::cout << fmt::format("  v_EMG / v_curvature = {:.3f}\n", ratio.get<double>());
  for (const auto& why : outcome.skipped) std::cout << "  skipped: " << why << "\n";
  std::cout << "  report: " << (fs::path(args.out) / "index.html").string() << "\n";
}

}  // namespace

void add_analyze_command(CLI::App& app) {
  auto args = std::make_shared<AnalyzeArguments>();
  auto* command = app.add_subcommand(
      "analyze",
      "Run every step a trial's data allow (tracking, wave fit, EMG bursts, phase lags, RFT\n"
      "prediction) and write results.h5, figures, tables and index.html to --out");
  command->add_option("trial", args->trial, "Trial file (HDF5); opened read-only");
  command->add_option("--video", args->video, "x-ray video (instead of a trial file)");
  command->add_option("--emg", args->emg, "EMG recording CSV/TXT/HDF5 (instead of a trial file)");
  command->add_option("--meta", args->meta,
                      "META.toml with --video/--emg: animal, svl_m, fps, px_per_mm, ...");
  command->add_option("--config", args->config,
                      "Analysis TOML: [analysis], [[electrodes]], [emg], ...");
  command->add_option("--out", args->out, "Output folder (replaced atomically)")->required();
  command->add_flag("--json", args->json,
                    "Print kinematics, electrodes, v_emg_over_v_curvature, skipped");
  command->callback([args] { run_analyze(*args); });
}

}  // namespace scincus::apps
