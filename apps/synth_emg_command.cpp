// scincus synth emg --out FILE.csv|FILE.h5: synthetic EMG with known bursts, and its truth.
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/cli_support.hpp"
#include "apps/commands.hpp"
#include "core/atomic_output.hpp"
#include "core/settings.hpp"
#include "core/trial_file.hpp"
#include "emg/readers.hpp"
#include "emg/synth.hpp"

namespace scincus::apps {
namespace {

struct SynthEmgArguments {
  std::string out, truth;
  int seed = 1;
  emg::SynthOptions options;
};

void run_synth_emg(SynthEmgArguments& args) {
  args.options.seed = std::uint64_t(args.seed);
  emg::validate(args.options);
  const auto bursts = emg::rhythmic_bursts(args.options);
  const auto recording = emg::render_emg(args.options, bursts);
  const auto truth = emg::truth_table(args.options, bursts);

  nlohmann::json channels = nlohmann::json::array();
  for (int c = 0; c < recording.channel_count(); ++c) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& b : truth) {
      if (b.channel == c) {
        list.push_back({{"onset_s", b.onset_s}, {"offset_s", b.offset_s}, {"open", b.open}});
      }
    }
    const auto& channel = recording.channels[std::size_t(c)];
    channels.push_back({{"name", channel.name},
                        {"s_svl", channel.s_svl.value_or(0.0)},
                        {"side", "left"},
                        {"bursts", list}});
  }
  const nlohmann::json document = {
      {"settings", core::settings_to_json(args.options)},
      {"onset_convention", "start of the rise; offset = end of the decay"},
      {"channels", channels}};
  const std::string extension = std::filesystem::path(args.out).extension().string();
  if (extension == ".h5" || extension == ".hdf5") {
    core::TrialOutput trial(args.out, false);
    core::write_emg(trial.file(), recording);
    core::write_bursts(trial.file(), truth, "/truth/emg_bursts");
    core::write_settings(trial.file(), "/truth/emg_settings", args.options);
    if (!args.truth.empty()) core::write_text_file(args.truth, document.dump(2) + "\n");
    trial.commit();
  } else {
    const std::string text = emg::recording_csv_text(recording);
    if (!args.truth.empty()) core::write_text_file(args.truth, document.dump(2) + "\n");
    core::write_text_file(args.out, text);
  }
  std::cout << fmt::format("{}: {} channels x {} samples at {} Hz, {} bursts\n", args.out,
                           recording.channel_count(), recording.sample_count(), recording.fs_hz,
                           truth.size());
}

// `synth` groups the generators of several modules; whichever registers first creates it.
CLI::App* synth_group(CLI::App& app) {
  const auto existing =
      app.get_subcommands([](CLI::App* sub) { return sub->get_name() == "synth"; });
  if (!existing.empty()) return existing.front();
  auto* synth =
      app.add_subcommand("synth", "Generate synthetic recordings with known ground truth");
  synth->require_subcommand(1);
  return synth;
}

}  // namespace

void add_synth_emg_command(CLI::App& app) {
  auto args = std::make_shared<SynthEmgArguments>();
  auto& o = args->options;
  auto* command = synth_group(app)->add_subcommand(
      "emg", "Synthetic multi-channel EMG with rhythmic bursts at known onsets and offsets");
  command
      ->add_option("--out", args->out, "Output: FILE.csv (time_s,ch1,...) or FILE.h5 (trial file)")
      ->required();
  command->add_option("--seed", args->seed, "Random seed")->capture_default_str();
  command->add_option("--fs", o.fs_hz, "Sampling rate, Hz")->capture_default_str();
  command->add_option("--duration-s", o.duration_s, "Record length, s")->capture_default_str();
  command->add_option("--channels", o.channels, "Number of channels")->capture_default_str();
  command->add_option("--snr-db", o.snr_db, "Burst power over baseline noise power, dB")
      ->capture_default_str();
  command->add_option("--burst-rate-hz", o.burst_rate_hz, "Bursts per second per channel")
      ->capture_default_str();
  command->add_option("--duty", o.duty, "Active fraction of each cycle")->capture_default_str();
  command->add_option("--hum-hz", o.hum_hz, "Mains hum (50 or 60; 0 = none)")
      ->capture_default_str();
  command->add_option("--drift-sd", o.drift_sd, "DC + slow drift amplitude, in baseline-noise SDs")
      ->capture_default_str();
  command->add_option("--ecg-rate-hz", o.ecg_rate_hz, "ECG-like spikes per second (0 = none)")
      ->capture_default_str();
  command->add_option("--truth", args->truth, "Ground truth JSON (bursts per channel, settings)");
  command->callback([args] { run_synth_emg(*args); });
}

}  // namespace scincus::apps
