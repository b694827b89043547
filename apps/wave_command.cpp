// scincus wave INPUT: travelling-wave fit (A, λ, f, v_w, v_x, η, A/λ with standard errors, R²)
// and curvature of marker tracks. INPUT is a trial file (reads /tracking/markers) or a TRACKS.csv
// (then --fps and --px-per-mm are required). Lab units (mm) on the terminal and in --json; SI in
// the trial file.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <type_traits>

#include <fmt/format.h>

#include "apps/cli_support.hpp"
#include "apps/commands.hpp"
#include "core/error.hpp"
#include "core/trial_file.hpp"
#include "core/wave_json.hpp"
#include "tracking/curvature.hpp"
#include "tracking/pixel_tracks.hpp"
#include "tracking/wave_fit.hpp"

namespace scincus::apps {
namespace {

struct WaveArguments {
  std::string input;
  double fps = 0.0;
  double px_per_mm = 0.0;
  double start_s = 0.0;
  double end_s = 1e300;
  std::string out;
  bool json = false;
  std::string loss = "huber";
  bool no_offset = false;
};

bool is_csv(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return extension == ".csv" || extension == ".txt";
}

void run_wave(const WaveArguments& args) {
  tracking::WaveFitOptions options;
  options.start_s = args.start_s;
  options.end_s = args.end_s;
  options.per_frame_offset = !args.no_offset;
  if (!tracking::parse(args.loss, options.loss)) {
    throw core::InputError("", "--loss", args.loss, "none, huber or cauchy");
  }
  if (args.start_s > args.end_s) {
    throw core::InputError("", "--end-s", core::format_value(args.end_s), "must be >= --start-s");
  }
  const bool csv = is_csv(args.input);
  core::MarkerTracks tracks;
  if (csv) {
    if (!(args.fps > 0.0)) {
      throw core::InputError("", "--fps", core::format_value(args.fps),
                             "a TRACKS.csv input needs the frame rate (> 0)");
    }
    if (!(args.px_per_mm > 0.0)) {
      throw core::InputError("", "--px-per-mm", core::format_value(args.px_per_mm),
                             "a TRACKS.csv input needs the scale (> 0)");
    }
    tracks = tracking::to_lab_frame(tracking::read_tracks_csv(args.input), args.fps,
                                    args.px_per_mm * 1e3);
  } else {
    const core::Hdf5File file = core::open_trial(args.input);
    tracks = core::read_tracks(file);
    if (args.fps > 0.0) tracks.fps = args.fps;  // labs' containers often lie about the rate
  }

  const tracking::WaveFit fit = tracking::fit_wave(tracks, options, args.input);
  if (!fit.ok()) {
    throw core::SolveError(args.input, "wave fit", std::string(to_string(fit.termination)),
                           fit.message);
  }
  // The estimator analyze uses, in the wave fit's heading frame.
  tracking::CurvatureOptions curvature_options;
  curvature_options.heading_rad = fit.heading_rad;
  const core::Field curvature = tracking::body_curvature(tracks, curvature_options);
  const core::Field angles = tracking::segment_angles(tracks);

  if (!args.out.empty()) {
    core::TrialOutput output(args.out, /*keep_existing=*/true);
    if (csv || !output.file().exists(core::trial_paths::kMarkers)) {
      core::write_tracks(output.file(), tracks);
    }
    tracking::write_wave_fit(output.file(), fit, options);
    tracking::write_curvature(output.file(), curvature, angles);
    output.commit();
  }

  const auto& w = fit.wave;
  if (args.json) {
    print_json(core::wave_json(w));
    return;
  }
  std::cout << fmt::format("{}: {} frames, {} markers; {}\n", args.input, w.frames, w.markers,
                           fit.message);
  core::WaveParameters::visit_fields([&](const core::FieldInfo& f, auto member) {
    using M = std::decay_t<decltype(w.*member)>;
    if constexpr (std::is_same_v<M, core::Estimate>) {
      const core::Estimate& e = w.*member;
      std::cout << fmt::format("  {:<14} {:>12.6g} ± {:<10.3g} {}\n", f.shown.label,
                               e.value * f.shown.scale, e.se * f.shown.scale, f.shown.unit);
    } else if constexpr (std::is_same_v<M, double>) {
      std::cout << fmt::format("  {:<14} {:>12.6f}\n", f.shown.label, w.*member);
    }
  });
}

}  // namespace

void add_wave_command(CLI::App& app) {
  auto args = std::make_shared<WaveArguments>();
  auto* command = app.add_subcommand(
      "wave", "Fit the travelling wave y = A sin(2pi/lambda (x + v_w t)) to marker tracks");
  command->add_option("input", args->input, "Trial file (reads /tracking/markers) or TRACKS.csv")
      ->required();
  command->add_option("--fps", args->fps, "Frame rate, frames/s (required for TRACKS.csv)");
  command->add_option("--px-per-mm", args->px_per_mm, "Scale, px/mm (required for TRACKS.csv)");
  command->add_option("--start-s", args->start_s, "First time used, s (trial clock)");
  command->add_option("--end-s", args->end_s, "Last time used, s (trial clock)");
  command->add_option("--out", args->out,
                      "Trial file to write /kinematics (and /tracking for a CSV input) into");
  command->add_option("--loss", args->loss, "Robust loss: huber (default), cauchy or none");
  command->add_flag("--no-offset", args->no_offset, "Do not fit a lateral offset per frame");
  command->add_flag("--json", args->json, "Print the parameters as JSON (mm units)");
  command->callback([args] { run_wave(*args); });
}

}  // namespace scincus::apps
