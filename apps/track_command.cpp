// scincus track INPUT: x-ray video (container, image folder or printf pattern) to marker tracks;
// scincus track --import FILE --format ...: a digitizing tool's 2D points to the same tracks.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "apps/cli_support.hpp"
#include "apps/commands.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/progress.hpp"
#include "core/settings.hpp"
#include "core/trial_file.hpp"
#include "tracking/field_of_view_output.hpp"
#include "tracking/pixel_tracks.hpp"
#include "tracking/point_import.hpp"
#include "tracking/video_tracking.hpp"

namespace scincus::apps {
namespace {

struct TrackArguments {
  std::string input;
  std::string import_file;
  std::string format;
  int camera = 1;
  double fps = 0.0;
  double px_per_mm = 0.0;
  std::string method = "model";
  std::string marker_profile = "auto";
  std::string out;
  std::string csv;
  std::string seed_csv;
  bool json = false;
  bool no_field = false;
  tracking::VideoTrackingOptions options;
};

struct TrackSummary {
  tracking::PixelTracks tracks;
  core::XrayInfo xray;
  double detected_fraction = 0.0;
  int identity_breaks = 0;
  int markers_requested = 0;
  std::optional<tracking::FieldOfView> field;
  std::optional<std::string> missing_report;
  std::optional<core::Termination> termination;  // tracked here (not for imported points)
  std::string message;
};

void check_arguments(const TrackArguments& args) {
  if (!(args.fps > 0))
    throw core::InputError("", "--fps", core::format_value(args.fps), "positive");
  if (!(args.px_per_mm > 0)) {
    throw core::InputError("", "--px-per-mm", core::format_value(args.px_per_mm), "positive");
  }
  if (args.import_file.empty() && args.input.empty()) {
    throw core::InputError("", "INPUT", "missing",
                           "a video, image folder or pattern, or --import FILE");
  }
  if (!args.import_file.empty() && !args.input.empty()) {
    throw core::InputError("", "INPUT", args.input, "either INPUT or --import FILE, not both");
  }
  if (!args.import_file.empty() && !args.seed_csv.empty()) {
    throw core::InputError("", "--seed-csv", args.seed_csv, "only with a video INPUT");
  }
  if (!args.import_file.empty() && args.format.empty()) {
    throw core::InputError("", "--format", "missing", "xmalab, dltdv or dlc with --import");
  }
}

TrackSummary track_from_video(TrackArguments& args) {
  if (!tracking::parse(args.method, args.options.detection.method)) {
    throw core::InputError("", "--method", args.method, "centroid, gaussian or model");
  }
  if (!tracking::parse(args.marker_profile, args.options.detection.marker_profile)) {
    throw core::InputError("", "--marker-profile", args.marker_profile, "auto, gaussian or disc");
  }
  if (!args.seed_csv.empty()) {
    // Seeds: frame 0 of a TRACKS.csv (e.g. a digitizer's points via `track --import ... --csv`).
    const tracking::PixelTracks seeds = tracking::read_tracks_csv(args.seed_csv);
    if (seeds.frames() < 1 || seeds.markers() < 1) {
      throw core::InputError(args.seed_csv, "frame 0", "no rows", "one row per marker");
    }
    args.options.seeds_px.clear();
    for (int j = 0; j < seeds.markers(); ++j) {
      if (!std::isfinite(seeds.x_px(0, j)) || !std::isfinite(seeds.y_px(0, j))) {
        throw core::InputError(args.seed_csv, fmt::format("frame 0, marker {}", j), "missing",
                               "a position for every marker in frame 0");
      }
      args.options.seeds_px.emplace_back(seeds.x_px(0, j), seeds.y_px(0, j));
    }
  }
  if (args.no_field) args.options.field.automatic = false;
  tracking::VideoReader reader(args.input);
  if (args.json) core::Progress::set_enabled_override(0);
  core::Progress progress("track", std::max(1, reader.frame_count_hint()));
  auto result = tracking::track_video(reader, args.options,
                                      [&](int frame) { progress.set(std::int64_t(frame) + 1); });
  progress.finish();
  TrackSummary summary;
  summary.xray.source_path = args.input;
  summary.xray.width = result.width;
  summary.xray.height = result.height;
  summary.detected_fraction = result.detected_fraction;
  summary.identity_breaks = result.identity_breaks;
  summary.markers_requested = result.markers_requested;
  summary.field = std::move(result.field);
  summary.missing_report = std::move(result.missing_report);
  summary.termination = result.termination;
  summary.message = std::move(result.message);
  summary.tracks = std::move(result.tracks);
  return summary;
}

TrackSummary track_from_import(const TrackArguments& args) {
  tracking::ImportOptions import;
  if (!tracking::parse(args.format, import.format)) {
    throw core::InputError(args.import_file, "--format", args.format, "xmalab, dltdv or dlc");
  }
  import.camera = args.camera;
  TrackSummary summary;
  summary.tracks = tracking::import_points(args.import_file, import);
  summary.xray.source_path = args.import_file;
  long present = 0;
  for (int k = 0; k < summary.tracks.frames(); ++k) {
    for (int j = 0; j < summary.tracks.markers(); ++j) {
      present +=
          std::isfinite(summary.tracks.x_px(k, j)) && std::isfinite(summary.tracks.y_px(k, j));
    }
  }
  const double entries = double(summary.tracks.frames()) * summary.tracks.markers();
  summary.detected_fraction = entries > 0 ? double(present) / entries : 0.0;
  return summary;
}

void run_track(TrackArguments& args) {
  check_arguments(args);
  TrackSummary summary =
      args.import_file.empty() ? track_from_video(args) : track_from_import(args);
  const double px_per_m = args.px_per_mm * 1e3;
  summary.xray.fps = args.fps;
  summary.xray.px_per_m = px_per_m;
  summary.xray.frame_count = summary.tracks.frames();

  // Outputs last, each atomic; the trial file is committed only after the CSV is in place.
  std::optional<core::TrialOutput> trial;
  if (!args.out.empty()) {
    trial.emplace(args.out, /*keep_existing=*/true);
    auto& file = trial->file();
    core::write_xray(file, summary.xray);
    core::write_tracks(file, tracking::to_lab_frame(summary.tracks, args.fps, px_per_m));
    file.write_attribute(core::trial_paths::kTracking, "detected_fraction",
                         summary.detected_fraction);
    file.write_attribute(core::trial_paths::kTracking, "identity_breaks",
                         std::int64_t(summary.identity_breaks));
    if (summary.field) tracking::write_field_of_view(file, *summary.field);
    if (args.import_file.empty()) {
      core::write_settings(file, "/tracking/settings", args.options);
    } else {
      file.write_attribute(core::trial_paths::kTracking, "import_format", args.format);
      file.write_attribute(core::trial_paths::kTracking, "import_camera",
                           std::int64_t(args.camera));
    }
  }
  if (!args.csv.empty()) tracking::write_tracks_csv(args.csv, summary.tracks);
  if (trial) trial->commit();

  if (args.json) {
    nlohmann::json out = {{"frames", summary.tracks.frames()},
                          {"markers", summary.tracks.markers()},
                          {"markers_requested", summary.markers_requested},
                          {"detected_fraction", number_or_null(summary.detected_fraction)},
                          {"identity_breaks", summary.identity_breaks}};
    if (summary.field) {
      out["field_of_view"] = std::string(tracking::to_string(summary.field->kind));
      out["field_usable_fraction"] = summary.field->usable_fraction();
    }
    out["missing"] =
        summary.missing_report ? nlohmann::json(*summary.missing_report) : nlohmann::json(nullptr);
    if (summary.termination) {
      out["termination"] = std::string(core::to_string(*summary.termination));
      out["message"] = summary.message;
    }
    print_json(out);
    return;
  }
  const std::string requested = summary.markers_requested > summary.tracks.markers()
                                    ? fmt::format(" (of {} requested)", summary.markers_requested)
                                    : std::string();
  fmt::print("{}: {} frames, {} markers{}, {:.1f} % detected, {} identity breaks\n",
             args.import_file.empty() ? args.input : args.import_file, summary.tracks.frames(),
             summary.tracks.markers(), requested, 100.0 * summary.detected_fraction,
             summary.identity_breaks);
}

}  // namespace

void add_track_command(CLI::App& app) {
  auto args = std::make_shared<TrackArguments>();
  auto& o = args->options;
  auto* command = app.add_subcommand(
      "track", "Find and link the markers of an x-ray video, or import a digitizing tool's points");
  command->add_option("input", args->input,
                      "Video file, folder of images (sorted by name) or printf pattern");
  command->add_option("--import", args->import_file,
                      "2D point file of XMALab, DLTdv or DeepLabCut");
  command->add_option("--format", args->format, "Format of --import: xmalab, dltdv or dlc");
  command->add_option("--camera", args->camera, "Camera in a multi-camera point file (1-based)")
      ->capture_default_str();
  command->add_option("--fps", args->fps, "Capture frame rate, frames/s")->required();
  command->add_option("--px-per-mm", args->px_per_mm, "Image scale, px/mm")->required();
  command->add_option("--markers", o.markers, "Markers to track (default: as many as visible)");
  command->add_option("--marker-diameter-px", o.detection.marker_diameter_px, "Marker diameter, px")
      ->capture_default_str();
  command
      ->add_option("--method", args->method, "Sub-pixel localization: model, centroid or gaussian")
      ->capture_default_str();
  command
      ->add_option(
          "--marker-profile", args->marker_profile,
          "Spot the model method fits: auto (a disc with its edge blur fitted to the first "
          "frames), gaussian or disc (a sharp opaque bead)")
      ->capture_default_str();
  command->add_option("--out", args->out, "Trial file to write or add /tracking to");
  command->add_option("--csv", args->csv, "TRACKS.csv: frame,marker,x_px,y_px,quality");
  command->add_option("--seed-csv", args->seed_csv,
                      "TRACKS.csv whose frame 0 seeds the markers (their order is kept)");
  command->add_option("--gate-px", o.linking.gate_px,
                      "Gating radius around a prediction, px (default: one diameter)");
  command->add_flag("--strict", o.strict,
                    "Fail when a requested marker is missing from any frame (default: warn)");
  command->add_option("--field-mask", o.field_mask,
                      "Image whose non-zero pixels are the field of view (default: found)");
  command->add_option("--field-polygon", o.field_polygon,
                      "Field of view as a polygon \"x1 y1 x2 y2 ...\", px (default: found)");
  command->add_option("--field-margin-px", o.field.margin_px,
                      "Margin inside the field edge, px (default: 3 diameters, at least 8)");
  command->add_flag("--no-field", args->no_field,
                    "Search the whole frame (no field-of-view detection)");
  command
      ->add_option("--min-likeness", o.detection.min_likeness,
                   "Weakest marker likeness of a detection, 0-1")
      ->capture_default_str();
  command->add_flag("--json", args->json,
                    "Print frames, markers, detected_fraction, identity_breaks, missing");
  command->callback([args] { run_track(*args); });
}

}  // namespace scincus::apps
