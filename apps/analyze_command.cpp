// scincus analyze TRIAL.h5 | --video V --emg E --meta META.toml [--config ANALYSIS.toml] --out DIR
// [--json]: every step whose inputs the trial holds, then the report. Parsing and printing only:
// the pipeline is analysis/ (analysis/pipeline.hpp), the science in the engines.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "analysis/assemble.hpp"
#include "analysis/pipeline.hpp"
#include "apps/cli_support.hpp"
#include "apps/commands.hpp"
#include "core/atomic_directory.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"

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

void run_analyze(const AnalyzeArguments& args) {
  if (args.trial.empty() && args.video.empty() && args.emg.empty()) {
    throw core::InputError("", "TRIAL", "missing", "a trial file, or --video/--emg with --meta");
  }
  if (!args.trial.empty() && (!args.video.empty() || !args.emg.empty())) {
    throw core::InputError("", "TRIAL", args.trial, "either TRIAL.h5 or --video/--emg, not both");
  }
  analysis::AnalysisConfig config;
  if (!args.config.empty()) config = analysis::load_analysis_config(args.config);
  if (args.json) core::Progress::set_enabled_override(0);  // stdout is the JSON; stderr stays quiet
  fs::path trial = args.trial;
  std::optional<core::ScratchDirectory> scratch;
  const analysis::RecordingPaths recordings{args.video, args.emg, args.meta};
  if (trial.empty()) {
    scratch.emplace(fs::path(args.out));
    const auto assembled = analysis::assemble_trial(recordings, scratch->path());
    analysis::apply_meta(assembled.meta, config);
    trial = assembled.path;
  }
  const analysis::AnalysisOutcome outcome = analysis::analyze_trial(
      trial, config, args.out, {recordings.video, recordings.emg, recordings.meta});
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
  for (const auto& what : outcome.warnings) std::cout << "  warning: " << what << "\n";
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
  command
      ->add_option(
          "--out", args->out,
          "Output folder: new, empty, or an earlier scincus report (its files listed in\n"
          ".scincus-manifest are replaced atomically; no other file is touched). A folder\n"
          "holding other files, or an input, is refused")
      ->required();
  command->add_flag("--json", args->json,
                    "Print kinematics, electrodes, v_emg_over_v_curvature, warnings, skipped");
  command->callback([args] { run_analyze(*args); });
}

}  // namespace scincus::apps
