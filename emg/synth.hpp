#pragma once
// Synthetic EMG with known bursts, deterministic from a seed: each burst is Gaussian noise
// band-limited to an EMG-like spectrum, shaped by a raised-cosine rise and decay, over white
// baseline noise, with optional mains hum, slow drift and ECG-like spikes.
//
// Ground truth convention: a burst's onset is the start of its rise and its offset the end of its
// decay (the amplitude is exactly zero outside [onset, offset]). SNR is the burst plateau's power
// over the baseline noise power, both over the full recorded band.
#include <cstdint>
#include <vector>

#include "core/burst.hpp"
#include "core/signal.hpp"

namespace scincus::emg {

struct SynthOptions {
  std::uint64_t seed = 1;
  double fs_hz = 10000.0;
  double duration_s = 10.0;
  int channels = 8;
  double snr_db = 10.0;
  double burst_rate_hz = 2.0;  // rhythmic mode: bursts per second per channel
  double duty = 0.35;          // fraction of each cycle a channel is active
  double lead_rest_s = 1.0;    // rest before the first cycle (rhythmic mode)
  double phase_step = 0.1;     // cycles of delay from one channel to the next (a travelling wave)
  double jitter = 0.05;        // uniform relative jitter of each cycle's period and duty
  double noise_sd = 10e-6;     // baseline noise SD, V (≈10 µV, intramuscular electrodes)
  double burst_low_hz = 30.0;  // burst spectrum: band-limited noise (4th-order Butterworth)
  double burst_high_hz = 300.0;
  double rise_s = 0.002;        // raised-cosine rise at the onset
  double decay_s = 0.004;       // raised-cosine decay ending at the offset
  double hum_hz = 0.0;          // mains hum frequency (50 or 60), 0 = none
  double hum_sd = 3.0;          // hum amplitude, in units of noise_sd
  double drift_sd = 0.0;        // slow drift + DC (0.2 Hz sine plus linear ramp), units of noise_sd
  double ecg_rate_hz = 0.0;     // ECG-like spikes per second, 0 = none
  double ecg_amplitude = 20.0;  // ECG spike peak, units of noise_sd
  double ecg_width_s = 0.008;   // Gaussian width (SD) of the QRS-like spike

  template <class V>
  void visit(V& v) {
    int seed_int = int(seed);
    v("seed", seed_int, "random seed");
    seed = std::uint64_t(seed_int);
    v("fs_hz", fs_hz, "sampling rate, Hz");
    v("duration_s", duration_s, "record length, s");
    v("channels", channels, "channels");
    v("snr_db", snr_db, "burst plateau power / baseline noise power, dB");
    v("burst_rate_hz", burst_rate_hz, "bursts per second per channel (rhythmic)");
    v("duty", duty, "active fraction of each cycle");
    v("lead_rest_s", lead_rest_s, "rest before the first cycle, s");
    v("phase_step", phase_step, "delay between consecutive channels, cycles");
    v("jitter", jitter, "relative jitter of period and duty");
    v("noise_sd", noise_sd, "baseline noise SD, V");
    v("burst_low_hz", burst_low_hz, "burst spectrum low edge, Hz");
    v("burst_high_hz", burst_high_hz, "burst spectrum high edge, Hz");
    v("rise_s", rise_s, "burst rise time, s");
    v("decay_s", decay_s, "burst decay time, s");
    v("hum_hz", hum_hz, "mains hum, Hz (0 = none)");
    v("hum_sd", hum_sd, "hum amplitude / noise SD");
    v("drift_sd", drift_sd, "drift amplitude / noise SD");
    v("ecg_rate_hz", ecg_rate_hz, "ECG-like spikes per second (0 = none)");
    v("ecg_amplitude", ecg_amplitude, "ECG spike peak / noise SD");
    v("ecg_width_s", ecg_width_s, "ECG spike Gaussian SD, s");
  }
};

// One burst to render: channel, onset and offset in seconds from the first sample, relative
// amplitude (1 = the SNR the options give).
struct SynthBurst {
  int channel = 0;
  double onset_s = 0.0;
  double offset_s = 0.0;
  double amplitude = 1.0;
};

void validate(const SynthOptions& options);

// The rhythmic pattern the options describe (sorted by channel, then onset); bursts that would run
// past the record end are clipped there.
std::vector<SynthBurst> rhythmic_bursts(const SynthOptions& options);

// Renders an explicit list of bursts (any pattern: a phase pattern from a model, a burst at t = 0,
// one running off the end) over the options' noise, hum, drift and ECG. Channels are named ch1…,
// placed evenly from 0.3 to 1.1 SVL on the left side.
core::EmgRecording render_emg(const SynthOptions& options, const std::vector<SynthBurst>& bursts);

// The ground truth as a burst table (open flags set where a burst touches either record end).
core::BurstTable truth_table(const SynthOptions& options, const std::vector<SynthBurst>& bursts);

}  // namespace scincus::emg
