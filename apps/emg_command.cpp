// scincus emg INPUT: filter an EMG recording, find each channel's bursts (onset, offset) and
// measure their intensity, normalized by rest. Parsing and printing only; the science is emg/.
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "apps/cli_support.hpp"
#include "apps/commands.hpp"
#include "core/atomic_output.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/settings.hpp"
#include "core/trial_file.hpp"
#include "emg/bursts.hpp"
#include "emg/readers.hpp"
#include "emg/sync.hpp"
#include "report/burst_csv.hpp"

namespace scincus::apps {
namespace {

struct EmgArguments {
  std::string input;
  std::optional<double> fs_hz;
  std::string channels, positions_svl, side, rest = "auto", band, method, config, channel_map;
  std::string envelope, notch;
  std::optional<double> h, min_duration_ms, min_gap_ms, envelope_hz, time_offset_s;
  std::optional<int> order;
  std::string trigger, out, csv;
  bool json = false, fill_nan = false;
};

std::pair<double, double> parse_range(const std::string& text, const std::string& field) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) {
    throw core::InputError("", field, text, "START:END (two numbers separated by a colon)");
  }
  try {
    std::size_t used_a = 0, used_b = 0;
    const std::string a = text.substr(0, colon), b = text.substr(colon + 1);
    const double first = std::stod(a, &used_a), second = std::stod(b, &used_b);
    if (used_a != a.size() || used_b != b.size()) throw std::invalid_argument(text);
    return {first, second};
  } catch (const std::logic_error&) {
    throw core::InputError("", field, text, "START:END (two numbers separated by a colon)");
  }
}

emg::BurstOptions build_options(const EmgArguments& args) {
  emg::BurstOptions options;
  if (!args.config.empty()) {
    const auto table = core::load_toml(args.config);
    const auto* section = table["emg"].as_table();
    core::load_settings(section ? *section : table, args.config, section ? "emg" : "", options);
  }
  if (!args.band.empty()) {
    std::tie(options.band_low_hz, options.band_high_hz) = parse_range(args.band, "--band");
  }
  if (!args.notch.empty() && !emg::parse(args.notch, options.notch)) {
    throw core::InputError("", "--notch", args.notch, "auto, none, 50 or 60");
  }
  if (!args.method.empty() && !emg::parse(args.method, options.method)) {
    throw core::InputError("", "--method", args.method, "threshold, double-threshold or tkeo");
  }
  if (!args.envelope.empty() && !emg::parse(args.envelope, options.envelope)) {
    throw core::InputError("", "--envelope", args.envelope, "rectify, rms or hilbert");
  }
  if (args.h) options.h = options.tkeo_h = *args.h;
  if (args.min_duration_ms) options.min_duration_ms = *args.min_duration_ms;
  if (args.min_gap_ms) options.min_gap_ms = *args.min_gap_ms;
  if (args.envelope_hz) options.envelope_hz = *args.envelope_hz;
  if (args.order) options.order = *args.order;
  if (args.rest != "auto") {
    options.rest_auto = false;
    std::tie(options.rest_start_s, options.rest_end_s) = parse_range(args.rest, "--rest");
  }
  return options;
}

nlohmann::json hum_json(const emg::HumReport& hum) {
  nlohmann::json lines = nlohmann::json::array();
  for (const auto& line : hum.lines) {
    lines.push_back({{"harmonic", line.harmonic},
                     {"frequency_hz", line.frequency_hz},
                     {"line_ratio", number_or_null(line.line_ratio)},
                     {"amplitude", line.amplitude}});
  }
  return {{"checked", hum.checked},
          {"hum_hz", hum.hum_hz ? nlohmann::json(*hum.hum_hz) : nlohmann::json(nullptr)},
          {"forced", hum.forced},
          {"removed", hum.removed},
          {"amplitude_rms", hum.amplitude_rms},
          {"line_ratio", number_or_null(hum.line_ratio)},
          {"lines", lines}};
}

std::string hum_text(const emg::HumReport& hum, const std::string& units) {
  if (!hum.checked && !hum.forced) return "not examined";
  if (!hum.hum_hz) return "none found";
  std::string harmonics;
  for (const auto& line : hum.lines) {
    harmonics += (harmonics.empty() ? "" : ",") + std::to_string(line.harmonic);
  }
  return fmt::format("{:.2f} Hz{} (harmonics {}), {:.3g} {} RMS, {}", *hum.hum_hz,
                     hum.forced ? " (forced)" : "", harmonics, hum.amplitude_rms, units,
                     hum.removed ? "removed" : "kept");
}

std::string bursts_csv(const emg::EmgAnalysis& analysis) {
  std::vector<std::string> names;
  for (const auto& channel : analysis.channels) names.push_back(channel.name);
  return report::csv_text(report::burst_csv(analysis.bursts(), names));
}

void run_emg(const EmgArguments& args) {
  auto read = emg::read_emg_file(args.input, args.fs_hz);
  auto& recording = read.recording;
  std::vector<double> trigger;
  if (!args.trigger.empty()) trigger = emg::take_channel(recording, args.trigger, args.input);
  if (!args.channels.empty()) {
    emg::select_channels(recording, emg::split_list(args.channels, "--channels"), args.input);
  }
  const int filled = emg::check_finite(recording, args.input, args.fill_nan);
  if (filled > 0)
    core::log().warn("{}: filled {} NaN samples by linear interpolation", args.input, filled);
  if (!args.channel_map.empty()) emg::apply_channel_map_file(recording, args.channel_map);
  std::optional<core::Side> side;
  if (!args.side.empty()) {
    side = core::parse_side(args.side);
    if (!side) throw core::InputError("", "--side", args.side, "left or right");
  }
  emg::apply_channel_map(recording,
                         args.positions_svl.empty()
                             ? std::vector<double>{}
                             : emg::parse_number_list(args.positions_svl, "--positions-svl"),
                         side);
  emg::BurstOptions options = build_options(args);
  const double input_offset_s = recording.time_offset_s;
  if (args.time_offset_s) emg::apply_time_offset(recording, *args.time_offset_s);
  if (!trigger.empty()) emg::align_to_trigger(recording, trigger, args.trigger);
  // --rest is given on the input file's clock; detection works on the trial clock.
  options.rest_start_s += recording.time_offset_s - input_offset_s;
  options.rest_end_s += recording.time_offset_s - input_offset_s;

  const emg::EmgAnalysis analysis = emg::analyze_emg(recording, options);

  // Outputs only after everything succeeded, each written atomically.
  if (!args.out.empty()) {
    core::TrialOutput trial(args.out, true);
    core::write_emg(trial.file(), recording);
    if (filled > 0)
      trial.file().write_attribute(core::trial_paths::kEmgRaw, "filled_nan_samples",
                                   std::int64_t(filled));
    core::write_bursts(trial.file(), analysis.bursts());
    core::write_settings(trial.file(), "/emg/settings", options);
    std::vector<double> rest_intensity;
    for (const auto& c : analysis.channels) rest_intensity.push_back(c.rest_intensity);
    core::write_vector(trial.file(), "/emg/rest_intensity", rest_intensity, recording.units);
    if (!args.csv.empty()) core::write_text_file(args.csv, bursts_csv(analysis));
    trial.commit();
  } else if (!args.csv.empty()) {
    core::write_text_file(args.csv, bursts_csv(analysis));
  }

  if (args.json) {
    nlohmann::json channels = nlohmann::json::array();
    for (const auto& c : analysis.channels) {
      nlohmann::json bursts = nlohmann::json::array();
      for (std::size_t i = 0; i < c.bursts.size(); ++i) {
        const auto& b = c.bursts[i];
        const emg::BurstFlags flags = i < c.flags.size() ? c.flags[i] : emg::BurstFlags{};
        bursts.push_back({{"onset_s", b.onset_s},
                          {"offset_s", b.offset_s},
                          {"intensity", number_or_null(b.intensity)},
                          {"normalized_intensity", number_or_null(b.normalized_intensity)},
                          {"open", b.open},
                          {"onset_at_bound", flags.onset_at_bound},
                          {"offset_at_bound", flags.offset_at_bound},
                          {"merged_after_refine", flags.merged},
                          {"hysteresis", flags.hysteresis},
                          {"long_window", flags.long_window},
                          {"low_frequency", flags.low_frequency}});
      }
      channels.push_back({{"name", c.name},
                          {"fs_hz", c.fs_hz},
                          {"rest_intensity", number_or_null(c.rest_intensity)},
                          {"flat", c.flat},
                          {"hum", hum_json(c.hum)},
                          {"warnings", c.warnings},
                          {"termination", std::string(core::to_string(c.termination))},
                          {"message", c.message},
                          {"bursts", bursts}});
    }
    print_json({{"channels", channels}, {"warnings", analysis.warnings()}});
    return;
  }
  std::cout << fmt::format("{} ({}, {} channels, {} Hz, {:.3f} s)\n", args.input,
                           emg::to_string(read.format), recording.channel_count(), recording.fs_hz,
                           double(recording.sample_count()) / recording.fs_hz);
  for (const auto& c : analysis.channels) {
    std::cout << fmt::format(
        "  {}: {} bursts; rest {:.3f}-{:.3f} s{}, rest intensity {:.4g} {}{}; hum: {}\n", c.name,
        c.bursts.size(), c.rest_start_s, c.rest_end_s, c.rest_auto ? " (auto)" : "",
        c.rest_intensity, recording.units,
        c.rejected_spikes > 0
            ? fmt::format("; {} low-frequency spikes (ECG-like) not counted", c.rejected_spikes)
            : std::string(),
        hum_text(c.hum, recording.units));
    for (const auto& w : c.warnings) std::cout << "    warning: " << w << "\n";
    for (const auto& b : c.bursts) {
      std::cout << fmt::format("    {:9.4f} - {:9.4f} s  intensity {:.4g}  x rest {:.3g}{}\n",
                               b.onset_s, b.offset_s, b.intensity, b.normalized_intensity,
                               b.open ? "  (open: runs off the end)" : "");
    }
  }
}

}  // namespace

void add_emg_command(CLI::App& app) {
  auto args = std::make_shared<EmgArguments>();
  auto* command = app.add_subcommand(
      "emg", "Filter an EMG recording and find each channel's bursts: onset, offset, intensity");
  command
      ->add_option("input", args->input,
                   "Recording: CSV (header with a time column, or --fs), headerless time,value "
                   "CSV, BioSPPy text, Vicon Devices CSV, or a trial file (.h5)")
      ->required();
  command->add_option("--fs", args->fs_hz, "Sampling rate, Hz (when the file has no time column)");
  command->add_option("--channels", args->channels, "Channels to analyse, comma-separated names");
  command->add_option("--positions-svl", args->positions_svl,
                      "Electrode positions along the body, SVL fractions, one per channel");
  command->add_option("--side", args->side, "Side of the electrodes: left or right");
  command->add_option("--channel-map", args->channel_map,
                      "TOML channel map: [[channel]] name, side, s_svl");
  command
      ->add_option("--rest", args->rest,
                   "Rest window START:END in s (input file's clock), or auto = quietest window")
      ->capture_default_str();
  command->add_option("--band", args->band, "Band-pass LO:HI in Hz (default 20:450)");
  command->add_option("--order", args->order, "Band-pass Butterworth order, even (default 4)");
  command->add_option("--notch", args->notch,
                      "Mains hum: auto (default: found per channel and removed), none, or 50|60 "
                      "(removed whether found or not); hum_method, hum_block_s in --config");
  command->add_option("--method", args->method, "threshold (default), double-threshold or tkeo");
  command->add_option("--envelope", args->envelope, "rectify (default), rms or hilbert");
  command->add_option("--envelope-hz", args->envelope_hz,
                      "Envelope low-pass cutoff, Hz (default 50)");
  command->add_option("--h", args->h,
                      "Threshold = rest mean + h * rest SD (default 4; 8 for tkeo)");
  command->add_option("--min-duration-ms", args->min_duration_ms,
                      "Shortest burst, ms (default 30)");
  command->add_option("--min-gap-ms", args->min_gap_ms, "Shorter gaps are merged, ms (default 50)");
  auto* offset = command->add_option("--time-offset-s", args->time_offset_s,
                                     "Clock offset: t_trial = t_emg + T");
  auto* trigger = command->add_option("--trigger", args->trigger,
                                      "Trigger channel; its first rising edge is video frame 0");
  offset->excludes(trigger);
  command->add_flag("--fill-nan", args->fill_nan,
                    "Interpolate NaN samples linearly (reported) instead of rejecting them");
  command->add_option("--config", args->config, "TOML file with an [emg] table of settings");
  command->add_option("--out", args->out,
                      "Trial file to write /emg/raw, /emg/channels, /emg/bursts");
  command->add_option("--csv", args->csv,
                      "Burst table: channel,onset_s,offset_s,duration_s,area,intensity,"
                      "normalized_intensity,open");
  command->add_flag("--json", args->json, "Print the bursts as JSON");
  command->callback([args] { run_emg(*args); });
}

}  // namespace scincus::apps
