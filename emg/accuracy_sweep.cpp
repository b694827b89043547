#include "emg/accuracy_sweep.hpp"

#include <fmt/format.h>

#include "emg/bursts.hpp"
#include "emg/evaluate.hpp"
#include "emg/synth.hpp"

namespace scincus::emg {

core::AccuracySweep detector_accuracy_sweep(bool quick) {
  SynthOptions synth;
  synth.duration_s = quick ? 6.0 : 60.0;
  synth.channels = quick ? 4 : 8;
  core::AccuracySweep sweep;
  sweep.module = "emg";
  sweep.title = fmt::format("burst onsets ({} channels, {:.0f} kHz, {:.0f} s, {:.0f} % duty)",
                            synth.channels, synth.fs_hz / 1e3, synth.duration_s, 100 * synth.duty);
  sweep.error_label = "median |onset error| (ms)";
  sweep.cost_label = "CPU ns per sample (whole pipeline)";
  sweep.reference = "the onsets the synthetic generator placed (emg/synth.hpp), matched by overlap";
  sweep.details = "emg.md";
  const BurstOptions defaults;
  for (const Method method : {Method::threshold, Method::double_threshold, Method::tkeo}) {
    for (const double snr_db : {20.0, 10.0, 3.0}) {
      synth.snr_db = snr_db;
      const auto truth_bursts = rhythmic_bursts(synth);
      const auto recording = render_emg(synth, truth_bursts);
      BurstOptions options;
      options.method = method;
      const double start = core::thread_cpu_seconds();
      const auto analysis = analyze_emg(recording, options);
      const double seconds = core::thread_cpu_seconds() - start;
      const auto score = score_detection(truth_table(synth, truth_bursts), analysis.bursts(),
                                         synth.channels, synth.duration_s);
      core::AccuracyPoint point;
      point.setting = fmt::format("{}, {:.0f} dB", to_string(method), snr_db);
      point.error = 1e3 * score.median_onset_error_s();
      point.cost = 1e9 * seconds / double(recording.samples.size());
      point.is_default = method == defaults.method && snr_db == 10.0;
      sweep.points.push_back(point);
    }
  }
  return sweep;
}

}  // namespace scincus::emg
