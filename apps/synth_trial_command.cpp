// scincus synth trial --out DIR: a synthetic x-ray trial (tracking's renderer) plus EMG (the emg
// generator) whose bursts follow a known phase-lag pattern relative to the body's curvature, with
// that pattern stored under /truth. The sample trial of sample_data/ and the end-to-end tests of
// `scincus analyze` are built with it.
#include <cmath>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/cli_support.hpp"
#include "apps/commands.hpp"
#include "core/atomic_directory.hpp"
#include "core/atomic_output.hpp"
#include "core/error.hpp"
#include "core/phase.hpp"
#include "core/trial_file.hpp"
#include "emg/synth.hpp"
#include "neuromech/phase_plan.hpp"
#include "tracking/xray_renderer.hpp"

namespace scincus::apps {
namespace {

struct SynthTrialArguments {
  std::string out;
  bool json = false;
  tracking::XraySynthOptions xray;
  emg::SynthOptions emg;
  std::vector<double> positions_svl = {0.3, 0.5, 0.7, 0.9, 1.1};
  std::string side = "left";
  double lag_start = 0.15;          // cycles, at the first electrode
  double lag_slope_per_svl = -0.3;  // cycles per SVL toward the tail
  double duty = 0.3;                // burst duration, fraction of a cycle
  double emg_rest_s = 0.4;          // no bursts before this time: the detector's rest window
  bool no_emg = false;
  int truth_rate_hz = 4000;  // sampling of the noise-free curvature for the truth
};

CLI::App* synth_group(CLI::App& app) {
  const auto existing =
      app.get_subcommands([](CLI::App* sub) { return sub->get_name() == "synth"; });
  if (!existing.empty()) return existing.front();
  auto* synth =
      app.add_subcommand("synth", "Generate synthetic recordings with known ground truth");
  synth->require_subcommand(1);
  return synth;
}

void run_synth_trial(SynthTrialArguments& args) {
  const auto side = core::parse_side(args.side);
  if (!side) throw core::InputError("", "--side", args.side, "left or right");
  if (!(args.duty > 0 && args.duty < 1)) {
    throw core::InputError("", "--duty", core::format_value(args.duty), "between 0 and 1");
  }
  // The video, trial and truth are staged together and put in place together; args.out follows
  // the output-folder rule (new, empty or scincus's own, never a folder of the user's).
  tracking::validate(args.xray);
  core::AtomicDirectory folder(args.out);
  const std::filesystem::path staging = folder.staging();
  const auto plan = tracking::render_synthetic_xray(staging, args.xray);
  const core::BodyWave& wave = plan.wave;
  const double duration = args.xray.frames / args.xray.fps;
  const double period = wave.period_s();
  const double svl_m = 0.6 * wave.length_m();  // as the renderer writes /meta@svl_m

  std::vector<neuromech::Electrode> electrodes;
  std::vector<double> lags;
  for (std::size_t c = 0; c < args.positions_svl.size(); ++c) {
    const double s_svl = args.positions_svl[c];
    electrodes.push_back({int(c), fmt::format("ch{}", c + 1), s_svl, s_svl * svl_m, *side});
    lags.push_back(args.lag_start + args.lag_slope_per_svl * (s_svl - args.positions_svl.front()));
  }
  // Noise-free curvature at the electrodes on the trial clock (the wave clock runs phase_s ahead).
  std::vector<double> times, wave_times, positions;
  for (int i = 0; i <= int(duration * args.truth_rate_hz); ++i) {
    times.push_back(double(i) / args.truth_rate_hz);
    wave_times.push_back(times.back() + args.xray.phase_s);
  }
  for (const auto& e : electrodes) positions.push_back(e.s_m);
  core::Field curvature = neuromech::model_curvature_field(wave, wave_times, positions);
  curvature.times_s = times;

  const auto bursts = neuromech::plan_phase_locked_bursts(curvature, period, electrodes, lags,
                                                          args.duty, args.emg_rest_s, duration);
  const double v_curvature = wave.arc_per_wavelength() * wave.lambda_m() * wave.f_hz();
  const double lag_slope_per_m = args.lag_slope_per_svl / svl_m;
  const double v_emg = neuromech::activation_wave_speed(v_curvature, lag_slope_per_m, period);

  core::TrialOutput trial(staging / "trial.h5", /*keep_existing=*/true);
  auto& file = trial.file();
  if (!args.no_emg) {
    emg::SynthOptions options = args.emg;
    options.duration_s = duration;
    options.channels = int(electrodes.size());
    std::vector<emg::SynthBurst> list;
    for (const auto& b : bursts) list.push_back({b.channel, b.onset_s, b.offset_s, 1.0});
    core::EmgRecording recording = emg::render_emg(options, list);
    for (std::size_t c = 0; c < electrodes.size(); ++c) {
      recording.channels[c].name = electrodes[c].name;
      recording.channels[c].side = electrodes[c].side;
      recording.channels[c].s_svl = electrodes[c].s_svl;
    }
    core::write_emg(file, recording);
    core::write_bursts(file, emg::truth_table(options, list), "/truth/emg_bursts");
    core::PhaseLagTable truth;
    for (std::size_t c = 0; c < electrodes.size(); ++c) {
      core::PhaseLagRow row;
      row.s_m = electrodes[c].s_m;
      row.s_svl = electrodes[c].s_svl;
      row.side = *side;
      row.measured_mean = core::wrap_phase(lags[c]);
      row.measured_sd = 0.0;
      for (const auto& b : bursts) row.n_cycles += b.channel == int(c);
      truth.push_back(row);
    }
    core::write_phase_lags(file, truth, "/truth/phase_lag");
    file.write_attribute("/truth", "v_curvature_m_s", v_curvature);
    file.write_attribute("/truth", "v_emg_m_s", v_emg);
    file.write_attribute("/truth", "v_emg_over_v_curvature", v_emg / v_curvature);
    file.write_attribute("/truth", "lag_start_cycles", args.lag_start);
    file.write_attribute("/truth", "lag_slope_cycles_per_svl", args.lag_slope_per_svl);
  }
  trial.commit();

  // truth.json gains the EMG part.
  const auto truth_path = staging / "truth.json";
  nlohmann::json truth = nlohmann::json::parse(core::read_text_file(truth_path));
  truth["generator"] = "scincus synth trial";
  if (!args.no_emg) {
    nlohmann::json channels = nlohmann::json::array();
    for (std::size_t c = 0; c < electrodes.size(); ++c) {
      channels.push_back({{"name", electrodes[c].name},
                          {"s_svl", electrodes[c].s_svl},
                          {"side", args.side},
                          {"lag_cycles", core::wrap_phase(lags[c])}});
    }
    truth["emg"] = {{"channels", channels},      {"fs_hz", args.emg.fs_hz},
                    {"snr_db", args.emg.snr_db}, {"duty", args.duty},
                    {"bursts", bursts.size()},   {"v_curvature_m_s", v_curvature},
                    {"v_emg_m_s", v_emg},        {"v_emg_over_v_curvature", v_emg / v_curvature}};
  }
  core::write_text_file(truth_path, truth.dump(2) + "\n");
  folder.commit();
  if (args.json) {
    print_json({{"out", args.out}, {"truth", truth}});
    return;
  }
  fmt::print(
      "{}: {} frames at {} fps, {} EMG channels, {} bursts, v_EMG/v_curvature = {:.3f} "
      "(xray.avi, trial.h5, truth.json)\n",
      args.out, args.xray.frames, args.xray.fps, args.no_emg ? 0 : electrodes.size(),
      args.no_emg ? 0 : bursts.size(), v_emg / v_curvature);
}

}  // namespace

void add_synth_trial_command(CLI::App& app) {
  auto args = std::make_shared<SynthTrialArguments>();
  auto& x = args->xray;
  x.f_hz = 3.0;
  args->emg.fs_hz = 2000.0;
  args->emg.snr_db = 15.0;
  auto* command = synth_group(app)->add_subcommand(
      "trial", "Synthetic x-ray video plus EMG with a known phase-lag pattern (truth in /truth)");
  command->add_option("--out", args->out, "Output folder: xray.avi, trial.h5, truth.json")
      ->required();
  command->add_option("--seed", x.seed, "Random seed of the video")->capture_default_str();
  command->add_option("--emg-seed", args->emg.seed, "Random seed of the EMG")
      ->capture_default_str();
  command->add_option("--frames", x.frames, "Video frames")->capture_default_str();
  command->add_option("--fps", x.fps, "Frame rate, frames/s")->capture_default_str();
  command->add_option("--markers", x.markers, "Lead markers")->capture_default_str();
  command->add_option("--frequency", x.f_hz, "Undulation frequency, Hz")->capture_default_str();
  command->add_option("--a-over-lambda", x.a_over_lambda, "Amplitude over wavelength")
      ->capture_default_str();
  command->add_option("--cnr", x.cnr, "Marker contrast-to-noise ratio")->capture_default_str();
  command->add_option("--width", x.width, "Image width, px")->capture_default_str();
  command->add_option("--height", x.height, "Image height, px")->capture_default_str();
  command->add_option("--emg-fs", args->emg.fs_hz, "EMG sampling rate, Hz")->capture_default_str();
  command->add_option("--snr-db", args->emg.snr_db, "EMG burst SNR, dB")->capture_default_str();
  command->add_option("--positions-svl", args->positions_svl, "Electrode positions, SVL")
      ->delimiter(',')
      ->capture_default_str();
  command->add_option("--side", args->side, "Electrode side: left or right")->capture_default_str();
  command->add_option("--lag-start", args->lag_start, "Phase lag at the first electrode, cycles")
      ->capture_default_str();
  command->add_option("--lag-slope", args->lag_slope_per_svl, "Change of lag per SVL, cycles")
      ->capture_default_str();
  command->add_option("--duty", args->duty, "Burst duration, fraction of a cycle")
      ->capture_default_str();
  command->add_option("--emg-rest-s", args->emg_rest_s, "Quiet lead-in before the first burst, s")
      ->capture_default_str();
  command->add_flag("--no-emg", args->no_emg, "Video only (a trial without EMG)");
  command->add_flag("--json", args->json, "Print the truth as JSON");
  command->callback([args] { run_synth_trial(*args); });
}

}  // namespace scincus::apps
